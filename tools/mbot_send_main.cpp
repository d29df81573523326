// mbot_send: publishes one message from the command line (for tests and for driving the stack by
// hand).
//   mbot_send goal X Y [THETA]      pose_xyt_t on PATH_REQUEST
//   mbot_send pose X Y [THETA]      pose_xyt_t on SLAM_POSE
//   mbot_send map FILE              occupancy_grid_t on SLAM_MAP (.map or .yaml)
//   mbot_send bad-map               an occupancy_grid_t whose num_cells does not match its size
//   mbot_send forks NAME|MM [--speed MM_S]  forklift_command_t on FORKLIFT_COMMAND
//   mbot_send drive V W             mbot_motor_command_t on MBOT_MOTOR_COMMAND (m/s, rad/s)
//   mbot_send particles N X Y SPREAD  particles_t on SLAM_PARTICLES: N around (X, Y), Gaussian
//                                   with SPREAD m (seeded: the same cloud every time; viewers)
// --channel overrides the channel, --utime the timestamp, --repeat sends it N times 50 ms apart.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <mbot_lcm_msgs/forklift_command_t.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/particles_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <random>
#include <thread>

#include "common/bus_lcm.hpp"
#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"

namespace {

mbot_lcm_msgs::forklift_command_t forks_message(const std::string& height, double speed,
                                                int64_t utime) {
  mbot_lcm_msgs::forklift_command_t m{};
  m.utime = utime;
  m.speed_mm_s = static_cast<float>(speed);
  char* end = nullptr;
  const double mm = std::strtod(height.c_str(), &end);
  if (end && *end == '\0' && end != height.c_str()) {
    m.height_mm = static_cast<float>(mm);
  } else {
    m.name = height;
  }
  return m;
}

mbot_lcm_msgs::particles_t particle_cloud(int n, double x, double y, double spread, int64_t utime) {
  std::mt19937 rng(1);
  std::normal_distribution<double> d(0.0, spread);
  std::uniform_real_distribution<double> heading(-3.14159, 3.14159);
  mbot_lcm_msgs::particles_t m{};
  m.utime = utime;
  m.num_particles = n;
  m.particles.resize(static_cast<size_t>(n));
  for (auto& p : m.particles) {
    p.pose = {utime, static_cast<float>(x + d(rng)), static_cast<float>(y + d(rng)),
              static_cast<float>(heading(rng))};
    p.parent_pose = p.pose;
    p.weight = 1.0 / n;
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mbot;
  CLI::App app{"publish one message"};
  app.require_subcommand(1);
  std::string channel, url, file;
  int64_t utime = 0;
  int repeat = 1;
  std::vector<double> xyt;
  app.add_option("--channel", channel, "channel (default per kind)");
  app.add_option("--utime", utime, "message utime");
  app.add_option("--repeat", repeat, "send N times, 50 ms apart")->check(CLI::Range(1, 100000));
  app.add_option("--lcm-url", url, "LCM provider URL");
  auto* goal = app.add_subcommand("goal", "goal pose on PATH_REQUEST");
  goal->add_option("xyt", xyt, "x y [theta] (nan accepted)")->required()->expected(2, 3);
  auto* pose = app.add_subcommand("pose", "robot pose on SLAM_POSE");
  pose->add_option("xyt", xyt, "x y [theta]")->required()->expected(2, 3);
  auto* map = app.add_subcommand("map", "map file on SLAM_MAP");
  map->add_option("file", file, ".map or .yaml")->required();
  auto* bad = app.add_subcommand("bad-map", "a malformed occupancy_grid_t on SLAM_MAP");
  auto* forks = app.add_subcommand("forks", "fork height on FORKLIFT_COMMAND");
  std::string height;
  double fork_speed = 0.0;
  forks->add_option("height", height, "down, carry, stack or millimetres")->required();
  forks->add_option("--speed", fork_speed, "mm/s (0 = the driver's default)");
  auto* drive = app.add_subcommand("drive", "body velocity on MBOT_MOTOR_COMMAND");
  std::vector<double> vw;
  drive->add_option("vw", vw, "v (m/s) w (rad/s)")->required()->expected(2);
  auto* particles = app.add_subcommand("particles", "a particle cloud on SLAM_PARTICLES");
  int n_particles = 0;
  std::vector<double> cloud;
  particles->add_option("n", n_particles, "how many")->required()->check(CLI::Range(1, 1000000));
  particles->add_option("xys", cloud, "x y spread (m)")->required()->expected(3);
  CLI11_PARSE(app, argc, argv);
  try {
    Bus bus(url);
    for (int i = 0; i < repeat; ++i) {
      if (*goal || *pose) {
        // no check: a non-finite goal is sent as given (the planner must answer it)
        const auto p = to_lcm<mbot_lcm_msgs::pose_xyt_t>(
            {utime, {xyt[0], xyt[1], xyt.size() > 2 ? xyt[2] : 0.0}});
        bus.publish(channel.empty() ? (*goal ? "PATH_REQUEST" : "SLAM_POSE") : channel, p);
      } else if (*map) {
        bus.publish(channel.empty() ? "SLAM_MAP" : channel, to_lcm(read_map(file), utime));
      } else if (*forks) {
        bus.publish(channel.empty() ? "FORKLIFT_COMMAND" : channel,
                    forks_message(height, fork_speed, utime));
      } else if (*drive) {
        mbot_lcm_msgs::mbot_motor_command_t m{};
        m.utime = utime;
        m.trans_v = static_cast<float>(vw[0]), m.angular_v = static_cast<float>(vw[1]);
        bus.publish(channel.empty() ? "MBOT_MOTOR_COMMAND" : channel, m);
      } else if (*particles) {
        bus.publish(channel.empty() ? "SLAM_PARTICLES" : channel,
                    particle_cloud(n_particles, cloud[0], cloud[1], cloud[2], utime));
      } else if (*bad) {
        mbot_lcm_msgs::occupancy_grid_t m{};
        m.utime = utime;
        m.width = 10, m.height = 10, m.meters_per_cell = 0.05f;
        m.num_cells = 7;
        m.cells.assign(7, 0);
        bus.publish(channel.empty() ? "SLAM_MAP" : channel, m);
      }
      if (i + 1 < repeat) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  } catch (const std::exception& e) {
    spdlog::error("mbot_send: {}", e.what());
    return 2;
  }
  return 0;
}
