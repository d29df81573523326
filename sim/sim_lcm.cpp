// Simulator messages and lockstep (see sim_lcm.hpp).
#include "sim/sim_lcm.hpp"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <sstream>

#include "common/messages_lcm.hpp"

namespace mbot::sim {

mbot_lcm_msgs::mbot_encoder_t encoders_to_lcm(const Simulator& s, int64_t utime,
                                              int64_t last_ticks[2]) {
  mbot_lcm_msgs::mbot_encoder_t enc{};
  enc.utime = utime;
  enc.leftticks = s.ticks(0);
  enc.rightticks = s.ticks(1);
  enc.left_delta = static_cast<int16_t>(enc.leftticks - last_ticks[0]);
  enc.right_delta = static_cast<int16_t>(enc.rightticks - last_ticks[1]);
  last_ticks[0] = enc.leftticks;
  last_ticks[1] = enc.rightticks;
  return enc;
}

mbot_lcm_msgs::mbot_imu_t to_lcm(const ImuReading& r, int64_t utime) {
  mbot_lcm_msgs::mbot_imu_t imu{};
  imu.utime = utime;
  for (int i = 0; i < 3; ++i) imu.gyro[i] = r.gyro[i], imu.accel[i] = r.accel[i];
  imu.tb_angles[2] = r.yaw;
  return imu;
}

mbot_lcm_msgs::sim_collision_t collision_to_lcm(const Simulator& s, int64_t utime) {
  mbot_lcm_msgs::sim_collision_t c{};
  c.utime = utime;
  c.in_contact = s.in_contact();
  c.total_collisions = s.collisions();
  c.x = static_cast<float>(s.true_pose().x);
  c.y = static_cast<float>(s.true_pose().y);
  return c;
}

TickMessages tick_messages(Simulator& s, int64_t last_ticks[2], bool read_imu) {
  const int64_t t = s.now_us();
  TickMessages m;
  m.encoders = encoders_to_lcm(s, t, last_ticks);
  if (read_imu) m.imu = to_lcm(s.imu(), t);  // a read restarts the IMU's averaging
  m.truth = mbot::to_lcm<mbot_lcm_msgs::pose_xyt_t>({t, s.true_pose()});
  m.timesync.utime = t;
  return m;
}

void CollisionReporter::update(Bus& bus, const std::string& channel, const Simulator& s,
                               int64_t t) {
  if (s.collisions() == last_ && t - last_pub_ < 1'000'000) return;
  if (s.collisions() != last_)
    spdlog::warn("sim: collision #{} at ({:.2f}, {:.2f})", s.collisions(),
                 static_cast<float>(s.true_pose().x), static_cast<float>(s.true_pose().y));
  bus.publish(channel, collision_to_lcm(s, t));
  last_ = s.collisions();
  last_pub_ = t;
}

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void pace(Bus& bus, double wall0_s, int64_t sim_us, double speed, const std::atomic<bool>& stop,
          const PacedDevice& device) {
  const double target = wall0_s + sim_us * 1e-6 / speed;
  while (!stop) {
    const double left = target - steady_seconds();
    if (left <= 0) break;
    if (!device.serve) {
      bus.handle(static_cast<int>(left * 1e3));
      continue;
    }
    const int fd = device.fd();
    pollfd p[2] = {{bus.raw().getFileno(), POLLIN, 0}, {fd, POLLIN, 0}};
    ::poll(p, fd >= 0 ? 2 : 1, std::min(1, static_cast<int>(left * 1e3)));
    while (bus.raw().handleTimeout(0) > 0) {
    }
    device.serve();
  }
}

int64_t wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Lockstep::Lockstep(Bus& bus, const std::string& participants, const std::string& ack_channel,
                   double absent_after_s)
    : bus_(bus), absent_after_s_(absent_after_s) {
  std::stringstream ss(participants);
  std::string p;
  while (std::getline(ss, p, ','))
    if (!p.empty()) names_.insert(p);
  bus_.subscribe<mbot_lcm_msgs::sim_ack_t>(ack_channel, [this](const auto& m) {
    if (absent_.erase(m.participant))
      spdlog::info("sim: lockstep: {} acknowledges again (t={:.3f} s): waited for from now on",
                   m.participant, m.utime * 1e-6);
    if (m.utime == waiting_for_) acked_.insert(m.participant);
  });
}

void Lockstep::pace_while_absent(int64_t sim_us, const std::atomic<bool>& stop,
                                 const PacedDevice& device) {
  if (absent_.empty()) {
    absent_wall0_ = -1;
    return;
  }
  if (absent_wall0_ < 0) absent_wall0_ = steady_seconds() - sim_us * 1e-6;
  pace(bus_, absent_wall0_, sim_us, 1.0, stop, device);
}

bool Lockstep::complete() const {
  for (const auto& p : names_)
    if (!acked_.count(p) && !absent_.count(p)) return false;
  return true;
}

void Lockstep::begin(int64_t utime) {
  waiting_for_ = utime;
  acked_.clear();
}

bool Lockstep::wait(const std::function<void()>& resend, const std::atomic<bool>& stop) {
  using clock = std::chrono::steady_clock;
  const int64_t utime = waiting_for_;
  const int limit_s = utime == 0 ? 30 : 10;
  const auto start = clock::now();
  const auto deadline = start + std::chrono::seconds(limit_s);
  auto next_resend = start + std::chrono::milliseconds(500);
  const bool may_leave = absent_after_s_ > 0 && utime > 0;
  while (!stop && !complete()) {
    bus_.handle(50);
    if (clock::now() > next_resend) {
      resend();
      next_resend = clock::now() + std::chrono::milliseconds(500);
    }
    if (may_leave &&
        std::chrono::duration<double>(clock::now() - start).count() > absent_after_s_) {
      for (const auto& p : names_)
        if (!acked_.count(p) && absent_.insert(p).second)
          spdlog::warn(
              "sim: lockstep: no SIM_ACK from {} for t={:.3f} s in {:.1f} s: going on "
              "without it, in real time, until it acknowledges again",
              p, utime * 1e-6, absent_after_s_);
      return true;
    }
    if (clock::now() > deadline) {
      std::string missing;
      for (const auto& p : names_)
        if (!acked_.count(p)) missing += p + " ";
      spdlog::error("sim: lockstep: no SIM_ACK for t={} from {}after {} s; stopping", utime,
                    missing, limit_s);
      return false;
    }
  }
  return true;
}

}  // namespace mbot::sim

namespace mbot::sim {

mbot_lcm_msgs::pallets_t to_lcm(const Warehouse& w, int64_t utime) {
  mbot_lcm_msgs::pallets_t m{};
  m.utime = utime;
  for (const auto& p : w.pallets()) {
    mbot_lcm_msgs::pallet_t q{};
    q.id = p.spec.id;
    q.x = static_cast<float>(p.spec.pose.x);
    q.y = static_cast<float>(p.spec.pose.y);
    q.theta = static_cast<float>(p.spec.pose.theta);
    q.z = static_cast<float>(p.z);
    q.place = static_cast<int8_t>(p.place);
    q.on = p.on;
    m.pallets.push_back(q);
  }
  m.num = static_cast<int32_t>(m.pallets.size());
  m.pushes = w.pushes();
  m.drops = w.drops();
  m.lifts = w.lifts();
  m.fork_height_mm = static_cast<float>(w.fork_height() * 1000.0);
  m.fork_tilt_deg = static_cast<float>(w.mechanics().tilt_deg());
  return m;
}

WarehouseLink::WarehouseLink(const World& world, const WarehouseOptions& o,
                             const std::string& servo_link)
    : wh_(world, o) {
  if (!servo_link.empty()) {
    pty_ = std::make_unique<forklift::PtyMaster>(servo_link);
    spdlog::info("sim: XL-320 servo bus on {} -> {}", servo_link, pty_->slave_path());
    servo_thread_ = std::thread([this] { answer_servos(); });
  }
}

WarehouseLink::~WarehouseLink() {
  stop_ = true;
  if (servo_thread_.joinable()) servo_thread_.join();
}

void WarehouseLink::answer_servos() {
  uint8_t buf[512];
  while (!stop_) {
    pollfd p{pty_->fd(), POLLIN, 0};
    const int r = ::poll(&p, 1, 20);
    if (r <= 0) continue;
    if (!(p.revents & POLLIN)) {  // no driver has the port open (POLLHUP): wait for one
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const size_t n = pty_->read_some(buf);
    if (n == 0) continue;
    std::vector<uint8_t> reply;
    {
      const std::lock_guard lock(servo_mutex_);
      reply = wh_.servo_bus().receive(std::span(buf, n));
    }
    if (!reply.empty()) pty_->write_all(reply);
  }
}

void WarehouseLink::update(Bus& bus, const std::string& channel, Simulator& s) {
  const int64_t t = s.now_us();
  if (last_us_ >= 0 && t > last_us_) {
    const double dt = (t - last_us_) * 1e-6;
    const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.001)));
    const std::lock_guard lock(servo_mutex_);
    for (int i = 0; i < n; ++i) wh_.step(dt / n, s.true_pose(), s.config().body_radius);
  }
  last_us_ = t;
  if (s.config().lidar_sees_pallets) {
    std::vector<LidarBox> boxes;
    for (const auto& p : wh_.pallets())
      boxes.push_back(
          {p.spec.pose.x, p.spec.pose.y, p.spec.pose.theta, p.spec.size_x / 2, p.spec.size_y / 2});
    s.set_lidar_boxes(std::move(boxes));
  }
  if (t - last_pub_ >= 100'000) {
    const std::lock_guard lock(servo_mutex_);
    bus.publish(channel, to_lcm(wh_, t));
    last_pub_ = t;
  }
}

}  // namespace mbot::sim

#include "common/trajectory.hpp"
#include "forklift/forklift_lcm.hpp"

namespace mbot::sim {

CameraLink::CameraLink(const World& world, const CameraOptions& o, uint64_t seed)
    : cam_(world.map, o),
      rng_(seed ^ 0xCA3E8A),
      next_us_(static_cast<int64_t>(1e6 / o.model.rate_hz)) {}

void CameraLink::update(Bus& bus, const std::string& channel, const Simulator& s,
                        const Warehouse& w) {
  const int64_t t = s.now_us();
  history_.push_back({t, s.true_pose()});
  const auto exposure = static_cast<int64_t>(cam_.options().exposure_ms * 1000.0);
  if (t < next_us_ + exposure) return;
  Pose2 a = s.true_pose(), b = s.true_pose();
  pose_at(history_, next_us_, a, 1'000'000);
  pose_at(history_, next_us_ + exposure, b, 1'000'000);
  const auto img = cam_.render(a, b, w.pallets(), rng_);
  const auto& m = cam_.options().model;
  bus.publish(channel, forklift::to_lcm_image(img, m.width, m.height, next_us_ + exposure / 2,
                                              static_cast<int>(exposure)));
  ++frames_;
  next_us_ += static_cast<int64_t>(1e6 / m.rate_hz);
  // Keep a second of history.
  while (history_.size() > 2 && history_.front().utime < t - 1'000'000)
    history_.erase(history_.begin());
}

}  // namespace mbot::sim

#include <CLI/CLI.hpp>

#include "mbot_firmware/firmware_settings.hpp"
#include "sim/sim_settings.hpp"

namespace mbot::sim {

void SimProcessOptions::add_to(CLI::App& app, settings::Settings& s) {
  s.bind("sim", sim_fields(sim));
  s.bind("camera", forklift::camera_fields(camera.model));
  app.add_flag("--camera", camera_on, "render the camera and publish CAMERA_IMAGE");
  app.add_option("--world", world_path, "world TOML (default: the embedded default maze)");
  app.add_option("--lidar-port", lidar_port,
                 "serve the lidar as an RPLIDAR A1 on a pseudo-terminal linked at this path "
                 "(rplidar_driver publishes LIDAR then; the simulator does not)");
  app.add_option("--board-port", board_port,
                 "emulate the MBot control board (our firmware core, the stock firmware's serial "
                 "protocol) on a pseudo-terminal linked at this path, for board_link; the "
                 "simulator then publishes neither MBOT_ENCODERS nor MBOT_IMU");
  s.bind("firmware", fw::firmware_fields(firmware).only_flags({}));
  app.add_option("--rt-priority", rt_priority,
                 "run at this SCHED_FIFO priority (1-99), so that the emulated board keeps its "
                 "tick times under load as a board's timer would (real time only)")
      ->check(CLI::Range(0, 99));
  app.add_option("--board-stats", board_stats,
                 "write the board's command latency (JSON) here at exit");
  app.add_option("--task", task_path,
                 "task TOML (config/tasks): its world, with the start and pallets the seed gives");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--speed", speed, "real-time factor; 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lockstep-absent-after", lockstep_absent_s,
                 "lockstep: a participant silent this many wall seconds is gone (killed): the "
                 "ticks go on without it, in real time, until it acknowledges again (0: stop)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", duration,
                 "stop after this much simulated time (s); 0 = run until killed");
  app.add_option("--servo-port", servo_port,
                 "emulate the fork servos on a pseudo-terminal linked at this path");
}

}  // namespace mbot::sim
