// eval relations: the relative pose error of a trajectory against a Kuemmerle et al. 2009
// .relations file (./mbot slam --carmen writes trajectory.txt). Targets: --max-trans, --max-rot.
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "evals/eval_common.hpp"
#include "slam/carmen.hpp"

namespace mbot::evals {

namespace {

using json = nlohmann::json;

/// mean_UNIT, std_UNIT, max_UNIT and the same of the squared errors.
json error_stats(const std::string& unit, double mean, double sd, double mx, double sq_mean,
                 double sq_std, double sq_max) {
  return {{"mean_" + unit, mean},    {"std_" + unit, sd},     {"max_" + unit, mx},
          {"squared_mean", sq_mean}, {"squared_std", sq_std}, {"squared_max", sq_max}};
}

int run_relations(const std::string& traj_path, const std::string& rel_path,
                  const std::string& json_path, double max_trans, double max_rot) {
  const auto tf = slam::read_trajectory(traj_path);
  const auto& traj = tf.poses;
  const int64_t bad = tf.bad_lines;
  if (traj.empty()) throw std::runtime_error(traj_path + ": no poses");
  const auto rf = slam::read_relations(rel_path);
  if (rf.relations.empty()) throw std::runtime_error(rel_path + ": no relations");
  const auto e = slam::evaluate_relations(traj, rf.relations);
  fmt::print(
      "relations: {} used, {} unmatched timestamps, {} bad relation lines, {} bad trajectory "
      "lines\n",
      e.used, e.unmatched, rf.bad_lines, bad);
  fmt::print(
      "  translational [m]:    mean {:.4f}  std {:.4f}  max {:.4f} | squared: mean {:.5f} std "
      "{:.5f} max {:.5f}\n",
      e.trans_mean, e.trans_std, e.trans_max, e.trans2_mean, e.trans2_std, e.trans2_max);
  fmt::print(
      "  rotational [deg]:     mean {:.3f}  std {:.3f}  max {:.3f} | squared: mean {:.4f} std "
      "{:.4f} max {:.4f}\n",
      e.rot_mean_deg, e.rot_std_deg, e.rot_max_deg, e.rot2_mean, e.rot2_std, e.rot2_max);
  write_json({{"used", e.used},
              {"unmatched", e.unmatched},
              {"bad_relation_lines", rf.bad_lines},
              {"translational", error_stats("m", e.trans_mean, e.trans_std, e.trans_max,
                                            e.trans2_mean, e.trans2_std, e.trans2_max)},
              {"rotational", error_stats("deg", e.rot_mean_deg, e.rot_std_deg, e.rot_max_deg,
                                         e.rot2_mean, e.rot2_std, e.rot2_max)}},
             json_path);
  if (e.used == 0) return 1;
  const bool ok =
      (max_trans <= 0 || e.trans_mean <= max_trans) && (max_rot <= 0 || e.rot_mean_deg <= max_rot);
  return verdict("relations", ok, "within the targets");
}

struct RelationsArgs {
  std::string traj, rel, json_path;
  double max_trans = 0.030, max_rot = 0.8;
  EvalSettings cfg;  ///< none bound: --config is accepted like everywhere
};

int run_relations_eval(const RelationsArgs& a) {
  return run_relations(a.traj, a.rel, a.json_path, a.max_trans, a.max_rot);
}

}  // namespace

void add_relations_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<RelationsArgs>();
  auto* sub =
      add_eval(app, ctx, "relations", "Kuemmerle et al. 2009 relative-pose error of a trajectory",
               a, run_relations_eval);
  sub->add_option("--traj", a->traj, "trajectory.txt (timestamp x y theta)")->required();
  sub->add_option("--relations", a->rel, ".relations file")->required();
  sub->add_option("--max-trans", a->max_trans, "target mean translational error (m); 0 = none");
  sub->add_option("--max-rot", a->max_rot, "target mean rotational error (deg); 0 = none");
}

}  // namespace mbot::evals
