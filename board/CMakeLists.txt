# The MBot board: its serial protocol (mbot_lcm_serial framing and packed messages), the host side
# of the link (board_link process) and the board emulator (the firmware core behind the protocol).
mbot_component(board DEPS common firmware_core forklift fmt::fmt LCM_DEPS common_lcm firmware_tools_lcm CLI11::CLI11)
