# civetweb (Debian libcivetweb-dev): the HTTP + WebSocket server (docs/viewer.md says why). Found
# by hand: Debian's civetweb-config.cmake also names the civetweb program, which the -dev package
# does not install, so find_package(civetweb) fails.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIB civetweb REQUIRED)
add_library(mbot_civetweb INTERFACE)
target_include_directories(mbot_civetweb SYSTEM INTERFACE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(mbot_civetweb INTERFACE ${CIVETWEB_LIB} ${CMAKE_DL_LIBS} Threads::Threads)
mbot_component(viewer DEPS common mbot_civetweb nlohmann_json::nlohmann_json
               LCM_DEPS common_lcm slam_lcm forklift_lcm CLI11::CLI11)
