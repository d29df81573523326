// The board_link process's loop (board_loop_lcm.hpp).
#include "board/board_loop_lcm.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fstream>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <mbot_lcm_msgs/sim_device_bytes_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>

namespace mbot::board {

LinkLoop::LinkLoop(Bus& bus, const ChannelNames& name, BoardLink& link, BoardBridge& bridge,
                   std::string lockstep, bool bus_clock, std::string after, std::string commander)
    : bus_(bus),
      name_(name),
      link_(link),
      bridge_(bridge),
      port_(link.options().port, link.options().reopen_s),
      lockstep_(std::move(lockstep)),
      after_(std::move(after)),
      commander_(std::move(commander)),
      bus_clock_(bus_clock) {
  bus_.subscribe<mbot_lcm_msgs::mbot_motor_command_t>(
      name_("MBOT_MOTOR_COMMAND"), [this](const auto& m) {
        try {
          auto [v, w] = fw::from_lcm(m);
          ++commands_;
          if (lidar_hold_) v = w = 0;
          last_cmd_us_ = (v == 0 && w == 0) ? -1 : (lockstep_.empty() ? host_us() : last_tick_);
          auto bytes = bridge_.command(v, w, wall_us());
          if (lockstep_.empty())
            send(std::move(bytes));
          else if (!bytes.empty())
            pending_cmd_ = std::move(bytes);  // the latest command goes out at the next tick
        } catch (const MessageError& e) {
          spdlog::warn("board_link: ignoring {}", e.what());
        }
      });
  bus_.subscribe<mbot_lcm_msgs::odometry_t>(name_("RESET_ODOMETRY"), [this](const auto& m) {
    send(bridge_.reset_odometry(m.x, m.y, m.theta, wall_us()));
    spdlog::info("board_link: odometry reset to ({:.2f}, {:.2f}, {:.2f})", m.x, m.y, m.theta);
  });
  if (link_.options().lidar_timeout_s > 0)
    bus_.subscribe<mbot_lcm_msgs::lidar_t>(name_("LIDAR"), [this](const auto&) {
      last_lidar_us_ = lockstep_.empty() ? host_us() : last_tick_;
    });
  if (bus_clock_)
    bus_.subscribe<mbot_lcm_msgs::timestamp_t>(name_("MBOT_TIMESYNC"), [this](const auto& m) {
      sync_utime_ = m.utime;
      sync_at_s_ = steady_s();
      if (lockstep_.empty()) return;
      if (m.utime <= last_tick_) return on_tick(m.utime);  // a resent tick: answered again
      tick_pending_ = std::max(tick_pending_, m.utime);
      try_tick();
    });
  if (!commander_.empty())
    bus_.subscribe<mbot_lcm_msgs::sim_ack_t>(name_("SIM_ACK"), [this](const auto& m) {
      if (m.participant != commander_) return;
      commander_acked_ = std::max(commander_acked_, m.utime);
      if (awaiting_ >= 0 && commander_acked_ >= awaiting_) end_tick(awaiting_);
    });
  if (!after_.empty())
    bus_.subscribe<mbot_lcm_msgs::sim_device_bytes_t>(
        name_("SIM_DEVICE_BYTES"), [this](const auto& m) {
          if (m.device != after_ + "_host") return;
          after_done_ = std::max(after_done_, m.utime);
          try_tick();
        });
}

void LinkLoop::try_tick() {
  if (tick_pending_ > last_tick_ && (after_.empty() || after_done_ >= tick_pending_))
    on_tick(tick_pending_);
}

double LinkLoop::steady_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

int64_t LinkLoop::wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int64_t LinkLoop::host_us() const {
  if (!bus_clock_) return wall_us();
  if (sync_utime_ < 0) return -1;  // not heard yet
  return sync_utime_ + static_cast<int64_t>((steady_s() - sync_at_s_) * 1e6);
}

void LinkLoop::send(std::vector<uint8_t> bytes) {
  if (!lockstep_.empty()) {
    pending_.insert(pending_.end(), bytes.begin(), bytes.end());
    return;
  }
  std::vector<std::string> said;
  port_.write(bytes, said);
  say(said);
}

void LinkLoop::guard_lidar(int64_t now) {
  if (last_lidar_us_ < 0 || now < 0) return;
  const double silent = (now - last_lidar_us_) * 1e-6;
  const bool hold = silent > link_.options().lidar_timeout_s;
  if (hold == lidar_hold_) return;
  lidar_hold_ = hold;
  if (hold) {
    ++lidar_holds_;
    spdlog::warn("board_link: LIDAR silent for {:.2f} s: the robot is held until it is back",
                 silent);
    send(bridge_.command(0, 0, wall_us()));
    pending_cmd_.clear();
  } else {
    spdlog::info("board_link: LIDAR back: commands pass again");
  }
}

void LinkLoop::guard_commands(int64_t now) {
  const double limit = link_.options().command_timeout_s;
  if (limit <= 0 || last_cmd_us_ < 0 || now < 0 || (now - last_cmd_us_) * 1e-6 <= limit) return;
  last_cmd_us_ = -1;
  ++command_stops_;
  spdlog::warn("board_link: no MBOT_MOTOR_COMMAND for {:.2f} s: the robot is stopped", limit);
  send(bridge_.command(0, 0, wall_us()));
}

void LinkLoop::say(std::vector<std::string>& said) {
  for (const auto& s : said) spdlog::info("board_link: {}", s);
  said.clear();
}

void LinkLoop::run(const std::atomic<bool>& stop) {
  if (!lockstep_.empty()) {
    while (!stop) bus_.handle(100);
    return;
  }
  while (!stop) service_realtime();
}

void LinkLoop::service_realtime() {
  std::vector<std::string> said;
  if (port_.ensure(steady_s(), said)) link_.restart(), timer_.disarm();
  pollfd p[3] = {
      {bus_.raw().getFileno(), POLLIN, 0}, {timer_.fd(), POLLIN, 0}, {port_.fd(), POLLIN, 0}};
  ::poll(p, port_.open() ? 3 : 2, 5);
  const int64_t now = host_us();
  const auto bytes = port_.read(0, said);
  if (now >= 0) {
    const auto r = link_.receive(bytes, now);
    port_.write(bridge_.publish(r, std::nullopt, wall_us()), said);
    if (bridge_.pwm_mode()) run_wheel_loop(!r.encoders.empty(), said);
    const auto sync = link_.poll(now);
    if (!sync.empty() && port_.open()) {
      port_.write(sync, said);
      if (!bus_clock_) bus_.publish(name_("MBOT_TIMESYNC"), mbot_lcm_msgs::timestamp_t{now});
    }
    for (auto& s : link_.news(now)) said.push_back(s);
  }
  while (bus_.raw().handleTimeout(0) > 0) {  // commands: written as they come
  }
  say(said);
  guard_lidar(now);
  guard_commands(now);
}

void LinkLoop::run_wheel_loop(bool got_reading, std::vector<std::string>& said) {
  const double period = bridge_.loop_period_s();
  if (got_reading && !timer_.armed()) timer_.arm(0.5 * period, period);
  const uint64_t due = timer_.expirations();
  if (due == 0) return;
  missed_deadlines_ += due - 1;
  port_.write(bridge_.loop_step(wall_us()), said);
  if (bridge_.loop_wants_rephase()) {
    timer_.disarm();  // armed again half a period after the next reading
    said.push_back("the board's readings drifted against the wheel loop's timer: rephased");
  }
}

Readings LinkLoop::read_tick() {
  // The simulator wrote this tick's frames before the tick; a pseudo-terminal passes them on
  // asynchronously, so wait for the tick's last frame (MOTOR_PWM), up to 200 ms.
  Readings all;
  std::vector<std::string> said;
  const double until = steady_s() + 0.2;
  while (port_.open() && all.duty.empty() && steady_s() < until) {
    auto r = link_.receive(port_.read(10, said), sync_utime_);
    auto add = [](auto& to, auto& from) { to.insert(to.end(), from.begin(), from.end()); };
    add(all.encoders, r.encoders), add(all.odometry, r.odometry), add(all.imu, r.imu);
    add(all.velocity, r.velocity), add(all.wheel_speeds, r.wheel_speeds);
    add(all.duty, r.duty), add(all.analog, r.analog);
  }
  say(said);
  return all;
}

void LinkLoop::on_tick(int64_t t) {
  if (t <= last_tick_) {  // the simulator resent the tick: again what it got
    if (t == last_tick_) bridge_.publish_held(t);
    if (t == last_tick_ && awaiting_ == t) return;  // still waiting for the commander
    publish_ack(bus_, name_("SIM_ACK"), t, lockstep_);
    return;
  }
  last_tick_ = t;
  std::vector<std::string> said;
  if (port_.ensure(steady_s(), said)) link_.restart(), sent_sync_ = false;
  const Readings r = sent_sync_ ? read_tick() : Readings{};
  if (r.encoders.empty()) {
    bridge_.publish_held(t);
    ++held_ticks_;
  } else {
    port_.write(bridge_.publish(r, t, wall_us()), said);
  }
  say(said);
  awaiting_ = t;
  if (commander_.empty() || commander_acked_ >= t) end_tick(t);
}

void LinkLoop::end_tick(int64_t t) {
  awaiting_ = -1;
  std::vector<std::string> said;
  guard_lidar(t);
  guard_commands(t);
  port_.write(pending_, said);
  port_.write(pending_cmd_, said);
  pending_.clear(), pending_cmd_.clear();
  if (port_.open()) {
    port_.write(link_.timesync(t), said);  // the tick's end marker for the simulator
    sent_sync_ = port_.open();
  }
  for (auto& s : link_.news(t)) said.push_back(s);
  say(said);
  publish_ack(bus_, name_("SIM_ACK"), t, lockstep_);
}

void LinkLoop::finish(const std::string& timing_json) {
  std::vector<std::string> said;
  port_.write(bridge_.stop(wall_us()), said);
  const auto& s = link_.stats();
  spdlog::info(
      "board_link: stopped; {} frames, {} bad checksums, {} unknown topics, {} wrong sizes, {} "
      "bytes skipped; {} commands; {} opens; {} ticks without a reading; held {} times for a "
      "silent LIDAR, stopped {} times for missing commands",
      s.frames, s.bad_checksums, s.unknown_topics, s.wrong_sizes, s.skipped_bytes, commands_,
      port_.opens(), held_ticks_, lidar_holds_, command_stops_);
  if (!bridge_.pwm_mode() || !lockstep_.empty()) return;
  const auto w = bridge_.loop_summary();
  const auto& t = w.steps;
  spdlog::info(
      "board_link: pwm wheel loop: {} periods, median {:.0f} us, jitter p50 {:.0f} us, p99 "
      "{:.0f} us, max {:.0f} us; {} missed deadlines, {} rephases; steps on a new reading {}, "
      "holding {}, stopping {}; reading age at use p50 {:.0f} us, p99 {:.0f} us; readings' "
      "arrival jitter p99 {:.0f} us",
      t.periods, t.median_us, t.jitter_p50_us, t.jitter_p99_us, t.jitter_max_us,
      missed_deadlines_, w.rephases, w.fresh, w.held, w.stopped, w.age_p50_us, w.age_p99_us,
      w.arrivals.jitter_p99_us);
  if (timing_json.empty()) return;
  std::ofstream f(timing_json);
  f << fmt::format(
      "{{\"periods\": {}, \"mean_period_us\": {:.1f}, \"median_period_us\": {:.1f}, "
      "\"jitter_p50_us\": {:.1f}, \"jitter_p99_us\": {:.1f}, \"jitter_max_us\": {:.1f}, "
      "\"missed_deadlines\": {}, \"rephases\": {}, \"fresh_steps\": {}, \"held_steps\": {}, "
      "\"stopped_steps\": {}, \"reading_age_p50_us\": {:.1f}, \"reading_age_p99_us\": {:.1f}, "
      "\"reading_age_max_us\": {:.1f}, \"arrival_median_period_us\": {:.1f}, "
      "\"arrival_jitter_p50_us\": {:.1f}, \"arrival_jitter_p99_us\": {:.1f}, "
      "\"arrival_jitter_max_us\": {:.1f}}}\n",
      t.periods, t.mean_us, t.median_us, t.jitter_p50_us, t.jitter_p99_us, t.jitter_max_us,
      missed_deadlines_, w.rephases, w.fresh, w.held, w.stopped, w.age_p50_us, w.age_p99_us,
      w.age_max_us,
      w.arrivals.median_us, w.arrivals.jitter_p50_us, w.arrivals.jitter_p99_us,
      w.arrivals.jitter_max_us);
}

}  // namespace mbot::board
