// LCM log source for replay (see log_source_lcm.hpp).
#include "slam/log_source_lcm.hpp"

#include <fmt/format.h>

#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>

#include "common/clock_align.hpp"
#include "common/lcm_types_lcm.hpp"
#include "common/log_survey_lcm.hpp"
#include "common/messages_lcm.hpp"
#include "common/trajectory.hpp"
#include "slam/scan_convention.hpp"

namespace mbot::slam {

namespace {

/// Wheel odometry from the course's cumulative encoder ticks (encoders only: a log's gyro units
/// vary), published as the firmware would.
struct EncoderOdometry {
  explicit EncoderOdometry(const fw::RobotGeometry& g) : odo(g, encoders_only()) {}
  static fw::OdometryOptions encoders_only() {
    fw::OdometryOptions o;
    o.fuse_gyro = false;
    return o;
  }
  std::optional<TimedPose> add(const mbot_lcm_msgs::mbot_encoder_t& m) {
    std::optional<TimedPose> out;
    if (!utime_ok(m.utime) || std::abs(m.leftticks) > kMaxUtime ||
        std::abs(m.rightticks) > kMaxUtime)
      return out;  // a corrupt message: its differences would overflow
    if (last_utime >= 0 && m.utime > last_utime) {
      odo.update(static_cast<int32_t>(m.leftticks - left),
                 static_cast<int32_t>(m.rightticks - right), 0.0f, false,
                 static_cast<float>((m.utime - last_utime) * 1e-6));
      const auto& p = odo.pose();
      out = TimedPose{m.utime, {p.x, p.y, p.theta}};
    }
    if (m.utime > last_utime) last_utime = m.utime, left = m.leftticks, right = m.rightticks;
    return out;
  }
  fw::Odometry odo;
  int64_t last_utime = -1, left = 0, right = 0;
};

struct Reading {
  SensorLog log;
  ClockSamples clocks;
  std::vector<HeadingSample> odo_h, gyro;
  LogSurvey survey;
};

void add_odometry(Reading& r, const TimedPose& p, int64_t log_time) {
  r.clocks.robot_lag.push_back(static_cast<double>(log_time) - static_cast<double>(p.utime));
  r.odo_h.push_back({p.utime, p.pose.theta});
  r.log.events.emplace_back(p);
}

void on_event(Reading& r, const LogEvent& ev, const ChannelNames& name, const LcmLogOptions& o,
              EncoderOdometry& enc) {
  r.survey.add(ev.channel, ev.data);
  if (ev.channel == name("TRUE_POSE")) {
    if (auto m = decode_as<mbot_lcm_msgs::pose_xyt_t>(ev)) {
      r.log.truth.push_back(from_lcm(*m));
      r.clocks.reference_lag.push_back(static_cast<double>(ev.timestamp) -
                                       static_cast<double>(m->utime));
    }
  } else if (ev.channel == name("ODOMETRY") && !o.odometry_from_encoders) {
    if (auto m = decode_as<mbot_lcm_msgs::odometry_t>(ev))
      add_odometry(r, from_lcm(*m), ev.timestamp);
    else
      ++r.log.bad_messages;
  } else if (ev.channel == name("MBOT_ENCODERS") && o.odometry_from_encoders) {
    if (auto m = decode_as<mbot_lcm_msgs::mbot_encoder_t>(ev)) {
      if (auto p = enc.add(*m)) add_odometry(r, *p, ev.timestamp);
    } else {
      ++r.log.bad_messages;
    }
  } else if (ev.channel == name("LIDAR")) {
    auto m = decode_as<mbot_lcm_msgs::lidar_t>(ev);
    try {
      if (!m) throw MessageError("undecodable");
      auto s = from_lcm(*m);
      if (o.flip_lidar) flip_angles(s);
      r.log.events.emplace_back(std::move(s));
    } catch (const MessageError&) {
      ++r.log.bad_messages;
    }
  } else if (ev.channel == name("MBOT_IMU")) {
    if (auto m = decode_as<mbot_lcm_msgs::mbot_imu_t>(ev); m && utime_ok(m->utime))
      r.gyro.push_back({m->utime, m->gyro[2]});
  } else if (ev.channel == name("SLAM_POSE")) {
    if (auto m = decode_as<mbot_lcm_msgs::pose_xyt_t>(ev)) r.log.log_slam.push_back(from_lcm(*m));
  }
}

/// What the replay will not find or should not trust, with the fix by name.
void check(Reading& r, const ChannelNames& name, const LcmLogOptions& o) {
  const auto& ch = r.survey.channels();
  const bool have_enc =
      ch.count(name("MBOT_ENCODERS")) && ch.at(name("MBOT_ENCODERS")).types.count("mbot_encoder_t");
  std::vector<ChannelExpectation> want{{"LIDAR", name("LIDAR"), "lidar_t", ""}};
  if (o.odometry_from_encoders)
    want.push_back({"MBOT_ENCODERS", name("MBOT_ENCODERS"), "mbot_encoder_t", ""});
  else
    want.push_back({"ODOMETRY", name("ODOMETRY"), "odometry_t",
                    have_enc ? fmt::format("the log has wheel encoders on {} (mbot_encoder_t): "
                                           "replay with --odometry-from-encoders",
                                           name("MBOT_ENCODERS"))
                             : "without odometry the scans cannot be replayed"});
  std::set<std::string> taken;
  for (const char* c : {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU", "ODOMETRY", "SLAM_POSE", "TRUE_POSE"})
    taken.insert(name(c));
  for (auto& p : r.survey.problems(want, taken)) r.log.warnings.push_back(p);
  // the replayed events themselves: the scans by pointer, the odometry sorted for pose_at
  std::vector<const LaserScan*> scans;
  std::vector<TimedPose> odometry;
  for (const auto& e : r.log.events) {
    if (const auto* s = std::get_if<LaserScan>(&e)) scans.push_back(s);
    if (const auto* p = std::get_if<TimedPose>(&e)) odometry.push_back(*p);
  }
  sort_by_time(odometry);
  const auto conv = check_scan_convention(scans, odometry, o.angle_sign);
  if (conv.looks_reversed())
    r.log.warnings.push_back(fmt::format(
        "the scans on {} turn the other way from the odometry in {} of {} turns: the lidar's "
        "angles look reversed ({}); replay with{} --lidar-flip",
        name("LIDAR"), conv.reversed, conv.turns,
        o.flip_lidar ? "they were flipped: the log's own convention was right" : "mirrored",
        o.flip_lidar ? "out" : ""));
  if (r.log.warnings.empty()) return;
  r.log.warnings.push_back("the log's channels: " + r.survey.summary());
}

}  // namespace

SensorLog read_lcm_log(const std::string& path, const ChannelNames& name, const LcmLogOptions& o) {
  Reading r;
  EncoderOdometry enc(o.geometry);
  LogReader reader(path);
  while (auto ev = reader.next()) {
    try {
      on_event(r, *ev, name, o, enc);
    } catch (const MessageError&) {  // decoded, but not usable (a non-finite pose, a bad time)
      ++r.log.bad_messages;
    }
  }
  check(r, name, o);
  if (auto cut = reader.end_problem(); !cut.empty())
    r.log.warnings.push_back(cut + ": replaying what came before it");
  auto& log = r.log;
  sort_by_time(log.truth);
  for (const auto& t : log.truth) r.clocks.reference_heading.push_back({t.utime, t.pose.theta});
  std::sort(r.odo_h.begin(), r.odo_h.end(), [](auto& a, auto& b) { return a.utime < b.utime; });
  r.clocks.robot_heading = r.odo_h;
  // Prefer the gyro: it sees the rotation when it happens.
  std::stable_sort(r.gyro.begin(), r.gyro.end(),
                   [](auto& a, auto& b) { return a.utime < b.utime; });
  if (r.gyro.size() > 20 && log.truth.size() > 20)
    r.clocks.robot_heading =
        integrate_gyro(r.gyro, gyro_scale_to_rad(r.gyro, r.clocks.reference_heading));
  log.clock_offset = align_clocks(r.clocks);
  return log;
}

}  // namespace mbot::slam
