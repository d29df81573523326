mbot_component(planning DEPS common LCM_DEPS common_lcm CLI11::CLI11)
