# Fuzz targets: one per reader or decoder, each a *_fuzz.cpp defining LLVMFuzzerTestOneInput.
# With MBOT_FUZZ (clang; ./mbot fuzz configures build/fuzz so) each is a libFuzzer executable,
# everything it links instrumented with ASan+UBSan and coverage (top-level CMakeLists). Without it
# (every gcc build, ASan or not) each links replay_main.cpp instead and replays the inputs it is
# given, so that the seeds and every saved crash input (fuzz/regressions/TARGET/) run as tests.
# scripts/fuzz.py builds the corpora from ../shared/data and runs either kind.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
add_library(fuzz_input STATIC fuzz_input.cpp)
target_include_directories(fuzz_input PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(fuzz_input PRIVATE ${MBOT_WARNINGS})
set(fuzz_links fuzz_input common_lcm slam_lcm planning sim mission forklift_lcm firmware_tools_lcm board
    lidar)
set(fuzz_names)
foreach(src ${fuzz_sources})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${stem})
  set(exe fuzz_${name})
  if(MBOT_FUZZ)
    add_executable(${exe} ${src})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} ${src} replay_main.cpp)
  endif()
  target_link_libraries(${exe} PRIVATE ${fuzz_links})
  target_compile_options(${exe} PRIVATE ${MBOT_WARNINGS})
  target_compile_definitions(${exe} PRIVATE MBOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  list(APPEND fuzz_names ${name})
  set(run python3 ${CMAKE_SOURCE_DIR}/scripts/fuzz.py --build ${CMAKE_BINARY_DIR}
      --shared ${MBOT_SHARED_DIR})
  if(MBOT_FUZZ)
    # the suite's short run of every target (./mbot fuzz runs them for as long as asked)
    add_test(NAME fuzz_${name} COMMAND ${run} --seconds 10 ${name})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  else()
    add_test(NAME fuzz_replay_${name} COMMAND ${run} --replay ${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS unit TIMEOUT 600)
  endif()
endforeach()
add_custom_target(fuzz_all)
foreach(name ${fuzz_names})
  add_dependencies(fuzz_all fuzz_${name})
endforeach()
