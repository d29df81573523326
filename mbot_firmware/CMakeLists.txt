add_subdirectory(core)
mbot_component(firmware_tools DEPS firmware_core common tomlplusplus::tomlplusplus LCM_DEPS common_lcm CLI11::CLI11)
