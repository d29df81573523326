# Embed the default world so `sim` and `./mbot demo` work without any file argument.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/worlds/default_maze.toml MBOT_DEFAULT_WORLD)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/default_world.hpp.in ${CMAKE_BINARY_DIR}/gen/sim/default_world.hpp @ONLY)
mbot_component(sim DEPS common forklift lidar board firmware_tools PkgConfig::APRILTAG tomlplusplus::tomlplusplus LCM_DEPS common_lcm forklift_lcm CLI11::CLI11)
target_include_directories(sim PUBLIC ${CMAKE_BINARY_DIR}/gen)
