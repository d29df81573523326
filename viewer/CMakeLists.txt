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
# civetweb's worker threads have a fixed stack, and glibc carves every loaded library's static TLS
# out of it: Ceres' glog and METIS (~60 kB, through slam_lcm, which the viewer needs only for
# conversions) left too little, and the first HTTP error page overflowed it. Libraries the viewer
# does not call are not loaded.
foreach(t mbot_viewer test_web_server test_viewer_lcm)
  if(TARGET ${t})
    target_link_options(${t} PRIVATE "LINKER:--as-needed")
  endif()
endforeach()
