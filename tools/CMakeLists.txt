# Bus utilities: mbot_send (one message by hand), mbot_inject (garbage and malformed messages for
# the robustness tests).
mbot_component(tools DEPS common LCM_DEPS common_lcm slam_lcm CLI11::CLI11)
