# MBot forklift autonomy stack: top-level build.
cmake_minimum_required(VERSION 3.22)
project(mbot_stack LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MBOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MBOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # gcc 12's vptr check stops every process at its first LCM message, inside LCM's own header
    # (lcm-cpp-impl.hpp:108, LCMMHUntypedSubscription::cb_func): a 10-line program that subscribes
    # and publishes once on memq:// shows it, clang 14 does not, and a runtime suppression cannot
    # (docs/reliability.md). The rest of UBSan stays on.
    add_compile_options(-fno-sanitize=vptr)
  endif()
endif()

option(MBOT_TSAN "Build with ThreadSanitizer (the threaded components' tests: ctest -L tsan)" OFF)
if(MBOT_TSAN)
  if(MBOT_SANITIZE)
    message(FATAL_ERROR "MBOT_TSAN and MBOT_SANITIZE cannot be combined (TSan excludes ASan)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

option(MBOT_FUZZ "Build the fuzz targets with libFuzzer (clang), ASan and UBSan" OFF)
if(MBOT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MBOT_FUZZ needs clang (libFuzzer); configure with CXX=clang++-14 CC=clang-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()
include(GoogleTest)
include(cmake/MbotHelpers.cmake)

# --- dependencies (Debian 12 packages, see scripts/setup.sh) ---
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)  # the pose graph (slam/pose_graph.cpp)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(JPEG REQUIRED)  # libjpeg-turbo: load_gray decodes JPEGs with it directly
find_package(ZLIB REQUIRED)  # crc32: the integrity trailer on our messages (common/message_seal.hpp)
# OpenCV from the module packages (no OpenCVConfig.cmake without the meta package).
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs calib3d videoio)
  find_library(OPENCV_${m}_LIB opencv_${m} REQUIRED)
endforeach()
add_library(mbot_opencv INTERFACE)
target_include_directories(mbot_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(mbot_opencv INTERFACE ${OPENCV_videoio_LIB} ${OPENCV_calib3d_LIB} ${OPENCV_imgcodecs_LIB}
                      ${OPENCV_imgproc_LIB} ${OPENCV_core_LIB})
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
find_library(APRILTAG_UTILS_LIB apriltag-utils REQUIRED)  # image_u8_destroy (the simulated camera)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)  # libyaml: the camera calibration reader

set(MBOT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Read-only shared data (logs, maps)")
set(MBOT_WARNINGS -Wall -Wextra -Werror)

add_subdirectory(lcmtypes)
add_subdirectory(common)
add_subdirectory(mbot_firmware)
add_subdirectory(motion_controller)
add_subdirectory(forklift)
add_subdirectory(lidar)
add_subdirectory(board)
add_subdirectory(sim)
add_subdirectory(slam)
add_subdirectory(planning)
add_subdirectory(mission)
add_subdirectory(viewer)
add_subdirectory(faults)
add_subdirectory(evals)
add_subdirectory(tools)
add_subdirectory(fuzz)
add_subdirectory(tests)
add_subdirectory(bench)
