mbot_component(planning DEPS common sim LCM_DEPS common_lcm CLI11::CLI11)
