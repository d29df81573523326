// eval step: body-velocity step responses on the in-process simulated robot, measured on the
// true body velocity (docs/evaluation.md). Targets: settle within 1% in <= 0.5 s, overshoot <= 5%.
#include <fmt/format.h>

#include <filesystem>

#include "common/plot.hpp"
#include "evals/eval_common.hpp"
#include "evals/sim_robot.hpp"
#include "sim/sim_settings.hpp"

namespace mbot::evals {

namespace {

using json = nlohmann::json;

using StepArgs = SimEvalArgs;

int run_step(const StepArgs& a) {
  const std::string& json_path = a.json_path;
  const std::string& png_dir = a.png_dir;
  struct Step {
    const char* signal;
    double cmd;
  };
  const std::vector<Step> steps = {{"v", 0.1}, {"v", 0.4}, {"v", -0.1}, {"v", -0.4},
                                   {"w", 1.0}, {"w", 4.0}, {"w", -1.0}, {"w", -4.0}};
  json out = json::array();
  bool ok = true;
  std::vector<Plot> plots;
  fmt::print("{:>6} {:>8} | {:>8} {:>10} {:>10}\n", "signal", "command", "rise_s", "overshoot%",
             "settle_s");
  for (const auto& st : steps) {
    SimRobotConfig cfg;
    cfg.sim = a.sim;
    cfg.fw = calibrated_firmware_config(a.sim);
    cfg.seed = a.seed;
    SimRobot h(open_room(), cfg);
    std::vector<double> t, y, c;
    for (int i = 0; i < 30; ++i) h.tick_command(0, 0);
    const double t0 = h.time_s();
    const bool isv = std::string(st.signal) == "v";
    for (int i = 0; i < 150; ++i) {
      const auto s = h.tick_command(isv ? st.cmd : 0.0, isv ? 0.0 : st.cmd);
      t.push_back(s.t);
      y.push_back(isv ? s.v_true : s.w_ground);
      c.push_back(st.cmd);
    }
    const auto m = step_metrics(t, y, t0, st.cmd);
    const bool pass = m.settle_1pct_s <= 0.5 && m.overshoot_pct <= 5.0;
    ok = ok && pass;
    fmt::print("{:>6} {:8.2f} | {:8.3f} {:10.2f} {:10.3f} {}\n", st.signal, st.cmd, m.rise_s,
               m.overshoot_pct, m.settle_1pct_s, pass ? "" : " MISS");
    out.push_back({{"signal", st.signal},
                   {"command", st.cmd},
                   {"rise_s", m.rise_s},
                   {"overshoot_pct", m.overshoot_pct},
                   {"settle_1pct_s", m.settle_1pct_s}});
    std::vector<double> tt;
    for (double x : t) tt.push_back(x - t0);
    Plot p(fmt::format("step {} = {:.2f} {}", st.signal, st.cmd, isv ? "m/s" : "rad/s"), "t [s]",
           isv ? "v [m/s]" : "w [rad/s]");
    p.add_line(tt, c, colors::kGray, "command", true);
    p.add_line(tt, y, colors::kBlue, isv ? "true (wheels)" : "true (ground)");
    std::vector<double> hi(tt.size(), st.cmd * 1.01), lo(tt.size(), st.cmd * 0.99);
    p.add_line(tt, hi, colors::kGreen, "+-1%", true);
    p.add_line(tt, lo, colors::kGreen, "", true);
    plots.push_back(std::move(p));
  }
  write_json({{"steps", out}}, json_path);
  if (!png_dir.empty()) {
    std::filesystem::create_directories(png_dir);
    save_grid(plots, 4, png_dir + "/step_responses.png", 500, 380);
    fmt::print("wrote {}/step_responses.png\n", png_dir);
  }
  return verdict("step", ok, "all targets met (settle <= 0.5 s within 1%, overshoot <= 5%)");
}

}  // namespace

void add_step_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<StepArgs>();
  a->cfg.settings.bind("sim", sim::sim_fields(a->sim));
  auto* sub = add_eval(app, ctx, "step", "body-velocity step responses", a, run_step);
  sub->add_option("--seed", a->seed, "simulator seed");
}

}  // namespace mbot::evals
