mbot_component(motion_controller DEPS common LCM_DEPS common_lcm sim CLI11::CLI11)
