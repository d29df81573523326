# Cross-build of the portable firmware core for Cortex-M0+ (see toolchain-cortex-m0plus.cmake).
# Proves the core builds freestanding: no exceptions, no RTTI, no heap after init.
cmake_minimum_required(VERSION 3.22)
project(mbot_firmware_m0plus LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_executable(mbot_firmware_m0plus.elf
  board_main.cpp
  ${ROOT}/mbot_firmware/core/control.cpp
  ${ROOT}/mbot_firmware/core/odometry.cpp
  ${ROOT}/mbot_firmware/core/firmware.cpp)
target_include_directories(mbot_firmware_m0plus.elf PRIVATE ${ROOT})
target_compile_options(mbot_firmware_m0plus.elf PRIVATE -Os -Wall -Wextra -Werror)
# No heap after init: malloc and friends are not linked in at all (a reference fails the link).
target_link_options(mbot_firmware_m0plus.elf PRIVATE -Wl,--wrap=malloc -Wl,--wrap=free
                    -Wl,--wrap=calloc -Wl,--wrap=realloc)
