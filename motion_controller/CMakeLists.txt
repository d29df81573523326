mbot_component(motion_controller DEPS common sim LCM_DEPS common_lcm CLI11::CLI11)
