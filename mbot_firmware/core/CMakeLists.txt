# Portable firmware core: freestanding-friendly C++ (no exceptions, RTTI or heap). Also cross-built
# for Cortex-M0+ by mbot_firmware/arm.
mbot_component(firmware_core)
if(TARGET firmware_core)
  target_compile_options(firmware_core PRIVATE -fno-exceptions -fno-rtti)
endif()
