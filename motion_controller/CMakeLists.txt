mbot_component(motion_controller DEPS common LCM_DEPS common_lcm CLI11::CLI11)
