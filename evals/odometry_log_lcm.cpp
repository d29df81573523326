// A real log's odometry inputs, and their replay (see odometry_log_lcm.hpp).
#include "evals/odometry_log_lcm.hpp"

#include <fmt/format.h>

#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <stdexcept>

#include "common/bus_lcm.hpp"
#include "common/messages_lcm.hpp"
#include "common/trajectory.hpp"

namespace mbot::evals {

OdometryLog read_odometry_log(const std::string& path) {
  OdometryLog l;
  LogReader reader(path);
  while (auto ev = reader.next()) {
    const bool enc = ev->channel == "MBOT_ENCODERS", imu = ev->channel == "MBOT_IMU",
               truth = ev->channel == "TRUE_POSE", odo = ev->channel == "ODOMETRY";
    if (!(enc || imu || truth || odo)) continue;
    try {
      if (enc) {
        const auto m = decode_as<mbot_lcm_msgs::mbot_encoder_t>(*ev);
        if (!m) throw MessageError("undecodable");
        l.enc.push_back({m->utime, m->leftticks, m->rightticks});
        l.clocks.robot_lag.push_back(static_cast<double>(ev->timestamp - m->utime));
      } else if (imu) {
        const auto m = decode_as<mbot_lcm_msgs::mbot_imu_t>(*ev);
        if (!m) throw MessageError("undecodable");
        l.gyro.push_back({m->utime, m->gyro[2]});
      } else if (truth) {
        const auto m = decode_as<mbot_lcm_msgs::pose_xyt_t>(*ev);
        if (!m) throw MessageError("undecodable");
        l.truth.push_back(from_lcm(*m));
        l.clocks.reference_lag.push_back(static_cast<double>(ev->timestamp - m->utime));
      } else {
        const auto m = decode_as<mbot_lcm_msgs::odometry_t>(*ev);
        if (!m) throw MessageError("undecodable");
        l.odometry.push_back(from_lcm(*m));
      }
    } catch (const MessageError&) {
      ++l.bad;
    }
  }
  if (auto cut = reader.end_problem(); !cut.empty())
    fmt::print(stderr, "warning: {}: using what came before it\n", cut);
  if (l.enc.size() < 10 || l.truth.size() < 10)
    throw std::runtime_error(fmt::format("{}: needs MBOT_ENCODERS and TRUE_POSE (found {} and {})",
                                         path, l.enc.size(), l.truth.size()));
  sort_by_time(l.truth);
  sort_by_time(l.odometry);
  for (const auto& t : l.truth) l.clocks.reference_heading.push_back({t.utime, t.pose.theta});
  return l;
}

fw::RobotGeometry fitted_geometry(const OdometryGeometry& geo) {
  fw::RobotGeometry g;
  g.ticks_per_rev = 1000.0f;
  g.wheel_radius[0] = static_cast<float>(geo.left_m_per_tick * 1000.0 / (2 * kPi));
  g.wheel_radius[1] = static_cast<float>(geo.right_m_per_tick * 1000.0 / (2 * kPi));
  g.track = static_cast<float>(geo.track_m);
  return g;
}

std::vector<Row> replay_odometry(const OdometryLog& l, const fw::RobotGeometry& g, double gscale,
                                 int64_t off, const fw::OdometryOptions& oo) {
  fw::Odometry odo(g, oo);
  Pose2 truth0, logged0;
  if (!pose_at(l.truth, l.enc.front().utime + off, truth0, kGap))
    throw std::runtime_error("TRUE_POSE does not cover the start of the encoder data");
  const bool have_logged0 = pose_at(l.odometry, l.enc.front().utime, logged0, kGap);
  std::vector<Row> rows;
  size_t ii = 0;
  for (size_t k = 0; k < l.enc.size(); ++k) {
    const auto& e = l.enc[k];
    while (ii + 1 < l.gyro.size() && l.gyro[ii + 1].utime <= e.utime) ++ii;
    const float gz = l.gyro.empty() ? 0.0f : static_cast<float>(l.gyro[ii].theta * gscale);
    if (k > 0) {
      const auto& p = l.enc[k - 1];
      const float dt = static_cast<float>((e.utime - p.utime) * 1e-6);
      odo.update(static_cast<int32_t>(e.left - p.left), static_cast<int32_t>(e.right - p.right), gz,
                 !l.gyro.empty(), dt);
    }
    Pose2 tp, lp;
    if (!pose_at(l.truth, e.utime + off, tp, kGap)) continue;
    const bool have_logged = have_logged0 && pose_at(l.odometry, e.utime, lp, kGap);
    const auto& ep = odo.encoder_pose();
    const auto& fp = odo.fused_pose();
    rows.push_back({(e.utime - l.enc.front().utime) * 1e-6,
                    relative(truth0, tp),
                    {ep.x, ep.y, ep.theta},
                    {fp.x, fp.y, fp.theta},
                    have_logged ? relative(logged0, lp) : Pose2{},
                    have_logged});
  }
  return rows;
}

}  // namespace mbot::evals
