# The forklift half: Dynamixel Protocol 2.0, the XL-320 (control table, emulated servo), the
# servo bus master, serial ports, the forklift driver.
mbot_component(forklift DEPS common fmt::fmt PkgConfig::APRILTAG ${APRILTAG_UTILS_LIB} PkgConfig::YAML JPEG::JPEG LCM_DEPS common_lcm CLI11::CLI11)
