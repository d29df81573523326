# Command-line utilities: mbot_send (one message by hand), mbot_inject (garbage and malformed
# messages for the robustness tests), mbot_config (the effective settings of a component).
mbot_component(tools DEPS common slam planning motion_controller sim firmware_tools forklift mission lidar board viewer
               LCM_DEPS common_lcm slam_lcm CLI11::CLI11)
