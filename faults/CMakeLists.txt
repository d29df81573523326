# The fault injector (./mbot eval faults): a relay between the processes that drops, delays,
# duplicates, reorders, corrupts or re-stamps their messages, keeping the lockstep in step.
mbot_component(faults DEPS common fmt::fmt LCM_DEPS common_lcm nlohmann_json::nlohmann_json CLI11::CLI11)
