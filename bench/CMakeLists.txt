# Google Benchmark programs; results are written to docs/, never asserted in tests.
add_executable(bench_slam slam_bench.cpp)
target_link_libraries(bench_slam PRIVATE slam_lcm sim common_lcm benchmark::benchmark)
target_compile_options(bench_slam PRIVATE ${MBOT_WARNINGS})
target_compile_definitions(bench_slam PRIVATE MBOT_SHARED_DIR="${MBOT_SHARED_DIR}" MBOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(bench_planning planning_bench.cpp)
target_link_libraries(bench_planning PRIVATE planning benchmark::benchmark)
target_compile_options(bench_planning PRIVATE ${MBOT_WARNINGS})
target_compile_definitions(bench_planning PRIVATE MBOT_SHARED_DIR="${MBOT_SHARED_DIR}" MBOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
