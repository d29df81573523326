// SLAM benchmarks: the particle-filter update (action model + sensor model + resampling) at
// 100 ... 10000 particles on a real scan from the BotLab drive_square log (~208 beams, course map)
// and on a simulated scan (~300 beams, default maze); and the mapping update per scan.
// Names: pf_update/<log|sim>/<particles>, mapping/<log|sim>.
#include <benchmark/benchmark.h>

#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <random>

#include "common/bus_lcm.hpp"
#include "sim/simulator.hpp"
#include "slam/slam.hpp"
#include "slam/slam_lcm.hpp"

using namespace mbot;
using namespace mbot::slam;

namespace {

struct Scene {
  OccupancyGrid map;
  LikelihoodField field;
  std::vector<BeamPoint> beams;
  Pose2 pose;
};

Scene log_scene() {
  Scene s;
  s.map = read_course_map(std::string(MBOT_SHARED_DIR) +
                          "/data/botlab/maps/sweep_drive_square_10mx10m_5cm.map");
  LogReader r(std::string(MBOT_SHARED_DIR) +
              "/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log");
  while (auto ev = r.next()) {
    if (ev->channel != "LIDAR") continue;
    auto m = decode_as<mbot_lcm_msgs::lidar_t>(*ev);
    if (!m) continue;
    const LaserScan ls = sanitize(from_lcm(*m), 0.1f, nullptr);
    s.beams = beams_in_reference_frame(ls, {0, {}}, {1, {}}, 0, 5.0);
    break;  // the first scan: the robot stands at the origin
  }
  s.field.build(s.map, FieldOptions{});
  return s;
}

Scene sim_scene() {
  Scene s;
  const auto world = sim::default_world();
  sim::Simulator sim(world, sim::SimConfig{}, 1);
  std::optional<LaserScan> sc;
  while (!sc) {
    sim.step();
    sc = sim.take_scan();
  }
  LaserScan ls;
  ls.ranges = sc->ranges;
  ls.thetas = sc->thetas;
  s.beams = beams_in_reference_frame(ls, {0, {}}, {1, {}}, 0, 5.0);
  s.map = world.map;
  s.pose = world.start;
  s.field.build(s.map, FieldOptions{});
  return s;
}

void pf_update(benchmark::State& st, const Scene* scene, int n) {
  PfOptions o;
  o.particles = n;
  o.augmented = false;
  ParticleFilter pf(o);
  std::mt19937_64 rng(1);
  pf.init_at(scene->pose, 0.02, 0.02, rng);
  Pose2 a = scene->pose, b = compose(scene->pose, Pose2{0.02, 0.0, 0.01});
  size_t beams = 0;
  for (const auto& q : scene->beams) beams += q.hit;
  for (auto _ : st) {
    pf.predict(a, b, rng);
    pf.weigh(scene->beams, scene->field, &scene->map);
    for (auto& p : pf.particles())
      p.weight = 1.0 / n + 1e-9 * (&p - pf.particles().data());  // force resampling
    pf.resample(rng, nullptr);
    std::swap(a, b);
    benchmark::DoNotOptimize(pf.particles().data());
  }
  st.counters["beams"] = static_cast<double>(beams);
  st.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

void mapping(benchmark::State& st, const Scene* scene) {
  OccupancyGrid g = scene->map;
  Mapper m;
  for (auto _ : st) {
    m.update(g, scene->pose, scene->beams);
    benchmark::DoNotOptimize(g.cells.data());
  }
}

}  // namespace

int main(int argc, char** argv) {
  static const Scene log = log_scene();
  static const Scene sim = sim_scene();
  for (int n : {100, 300, 500, 1000, 10000}) {
    benchmark::RegisterBenchmark(("pf_update/log/" + std::to_string(n)).c_str(), pf_update, &log, n)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("pf_update/sim/" + std::to_string(n)).c_str(), pf_update, &sim, n)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("mapping/log", mapping, &log)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("mapping/sim", mapping, &sim)->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
