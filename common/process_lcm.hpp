// The frame every process's main shares: its command line (the options and settings components
// it adds, --config profiles, the bus flags --lcm-url, --channel and --lockstep), the settings
// applied after parsing (profiles, then flags, then bounds), and one error path: an exception is
// logged as "NAME: what" and the process exits with 2.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "common/bus_lcm.hpp"
#include "common/settings.hpp"

namespace mbot {

struct ProcessSpec {
  std::string name;                                            ///< log prefix ("slam")
  std::string description;                                     ///< --help's first line
  std::string lockstep_help = "participant name for SIM_ACK";  ///< "" = no --lockstep
};

/// options(app, settings): add the process's own options and bind its settings components.
/// run(flags): the process; its return value is the exit code.
int run_process(int argc, char** argv, const ProcessSpec& spec,
                const std::function<void(CLI::App&, settings::Settings&)>& options,
                const std::function<int(const ProcessFlags&)>& run);

}  // namespace mbot
