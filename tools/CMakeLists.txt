mbot_component(tools DEPS sim slam planning firmware_tools firmware_core motion_controller common nlohmann_json::nlohmann_json
               LCM_DEPS common_lcm slam_lcm CLI11::CLI11)
