// The processes' common frame (see process_lcm.hpp).
#include "common/process_lcm.hpp"

namespace mbot {

int run_process(int argc, char** argv, const ProcessSpec& spec,
                const std::function<void(CLI::App&, settings::Settings&)>& options,
                const std::function<int(const ProcessFlags&)>& run) {
  CLI::App app{spec.description};
  settings::Settings settings;
  ProcessFlags flags;
  options(app, settings);
  settings.add_flags(app);
  flags.add_to(app, spec.lockstep_help);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    settings.apply();
    return run(flags);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", spec.name, e.what());
    return 2;
  }
}

}  // namespace mbot
