#include "forklift/forklift_lcm.hpp"

#include <cmath>

#include "common/bus_lcm.hpp"

namespace mbot::forklift {

ForkliftCommand from_lcm(const mbot_lcm_msgs::forklift_command_t& m) {
  if (m.name.empty() && !std::isfinite(m.height_mm))
    throw MessageError("FORKLIFT_COMMAND: non-finite height");
  if (!std::isfinite(m.speed_mm_s)) throw MessageError("FORKLIFT_COMMAND: non-finite speed");
  return {m.name, m.height_mm, m.speed_mm_s};
}

mbot_lcm_msgs::forklift_command_t to_lcm(const ForkliftCommand& c, int64_t utime) {
  mbot_lcm_msgs::forklift_command_t m{};
  m.utime = utime;
  m.name = c.name;
  m.height_mm = static_cast<float>(c.height_mm);
  m.speed_mm_s = static_cast<float>(c.speed_mm_s);
  return m;
}

mbot_lcm_msgs::forklift_status_t to_lcm(const ForkliftStatus& s, int64_t utime) {
  mbot_lcm_msgs::forklift_status_t m{};
  m.utime = utime;
  m.height_mm = static_cast<float>(s.height_mm);
  m.target_mm = static_cast<float>(s.target_mm);
  m.moving = s.moving;
  m.load = static_cast<float>(s.load);
  m.lifted_n = static_cast<float>(s.lifted_n);
  int errors = 0;
  double volts = 0;
  for (const auto& sv : s.servos) {
    errors |= sv.hardware_error;
    volts = std::max(volts, sv.voltage);
  }
  m.servo_errors = errors;
  m.temperature_c = s.temperature_c;
  m.voltage = static_cast<float>(volts);
  m.sync_error_mm = static_cast<float>(s.sync_error_mm);
  m.out_of_sync = s.out_of_sync;
  m.sync_corrections = s.sync_corrections;
  m.fault = s.fault;
  m.error = s.error;
  return m;
}

}  // namespace mbot::forklift

#include <Eigen/Geometry>

namespace mbot::forklift {

GrayView from_lcm(const mbot_lcm_msgs::image_t& m) {
  if (m.pixel_format != kPixelGray8) {
    throw MessageError("CAMERA_IMAGE: pixel format " + std::to_string(m.pixel_format) +
                       " (only 1 = GRAY8)");
  }
  if (m.width < 1 || m.height < 1 || m.width > 8192 || m.height > 8192) {
    throw MessageError("CAMERA_IMAGE: size " + std::to_string(m.width) + "x" +
                       std::to_string(m.height) + " outside 1..8192");
  }
  if (m.row_stride < m.width) throw MessageError("CAMERA_IMAGE: row stride below the width");
  if (static_cast<int64_t>(m.size) != static_cast<int64_t>(m.row_stride) * m.height ||
      m.data.size() != static_cast<size_t>(m.size)) {
    throw MessageError("CAMERA_IMAGE: " + std::to_string(m.data.size()) + " bytes for " +
                       std::to_string(m.height) + " rows of " + std::to_string(m.row_stride));
  }
  return {m.width, m.height, m.row_stride, m.data.data()};
}

mbot_lcm_msgs::image_t to_lcm_image(const std::vector<uint8_t>& gray, int width, int height,
                                    int64_t utime, int exposure_us) {
  mbot_lcm_msgs::image_t m{};
  m.utime = utime;
  m.width = width;
  m.height = height;
  m.row_stride = width;
  m.pixel_format = kPixelGray8;
  m.exposure_us = exposure_us;
  m.size = static_cast<int32_t>(gray.size());
  m.data = gray;
  return m;
}

mbot_lcm_msgs::mbot_apriltag_array_t to_lcm(const std::vector<TagDetection>& tags, int64_t utime) {
  mbot_lcm_msgs::mbot_apriltag_array_t a{};
  a.utime = utime;
  for (const auto& t : tags) {
    if (!t.pose) continue;
    mbot_lcm_msgs::mbot_apriltag_t m{};
    m.tag_id = t.id;
    m.pose.utime = utime;
    m.pose.x = static_cast<float>(t.pose->t.x());
    m.pose.y = static_cast<float>(t.pose->t.y());
    m.pose.z = static_cast<float>(t.pose->t.z());
    const Eigen::Vector3d rpy = t.pose->R.eulerAngles(2, 1, 0);  // yaw, pitch, roll
    m.pose.angles_rpy[0] = static_cast<float>(rpy(2));
    m.pose.angles_rpy[1] = static_cast<float>(rpy(1));
    m.pose.angles_rpy[2] = static_cast<float>(rpy(0));
    const Eigen::Quaterniond q(t.pose->R);
    m.pose.angles_quat[0] = static_cast<float>(q.x());
    m.pose.angles_quat[1] = static_cast<float>(q.y());
    m.pose.angles_quat[2] = static_cast<float>(q.z());
    m.pose.angles_quat[3] = static_cast<float>(q.w());
    a.detections.push_back(m);
  }
  a.array_size = static_cast<int32_t>(a.detections.size());
  return a;
}

mbot_lcm_msgs::pallet_detections_t to_lcm(const FrameResult& r,
                                          const std::vector<const TrackedPallet*>& tracks,
                                          int64_t utime) {
  mbot_lcm_msgs::pallet_detections_t out{};
  out.utime = utime;
  out.rejected = r.rejected;
  for (size_t i = 0; i < r.pallets.size(); ++i) {
    const auto& o = r.pallets[i];
    mbot_lcm_msgs::pallet_detection_t d{};
    d.pallet_id = o.pallet_id;
    d.x_robot = static_cast<float>(o.in_robot.x);
    d.y_robot = static_cast<float>(o.in_robot.y);
    d.theta_robot = static_cast<float>(o.in_robot.theta);
    const TrackedPallet* t = i < tracks.size() ? tracks[i] : nullptr;
    d.in_map = t != nullptr;
    const Eigen::Matrix3d& cov = t ? t->cov : o.cov;
    if (t) {
      d.x_map = static_cast<float>(t->pose.x);
      d.y_map = static_cast<float>(t->pose.y);
      d.theta_map = static_cast<float>(t->pose.theta);
    }
    for (int k = 0; k < 9; ++k) d.cov[k] = static_cast<float>(cov(k / 3, k % 3));
    d.z = static_cast<float>(o.z);
    d.tag_ids = o.tag_ids;
    d.num_tags = static_cast<int32_t>(d.tag_ids.size());
    d.reliable = o.reliable;
    d.range_m = static_cast<float>(o.range_m);
    d.face = static_cast<int8_t>(o.face);
    out.detections.push_back(d);
  }
  out.num = static_cast<int32_t>(out.detections.size());
  for (const auto& t : r.tags) {
    mbot_lcm_msgs::pallet_tag_t tag{};
    tag.id = t.id;
    tag.margin = static_cast<float>(t.decision_margin);
    for (int k = 0; k < 4; ++k) {
      tag.corners_px[2 * k] = static_cast<float>(t.corners[static_cast<size_t>(k)].x());
      tag.corners_px[2 * k + 1] = static_cast<float>(t.corners[static_cast<size_t>(k)].y());
    }
    out.tags.push_back(tag);
  }
  out.num_tags = static_cast<int32_t>(out.tags.size());
  return out;
}

}  // namespace mbot::forklift

namespace mbot::forklift {

ForkliftStatus from_lcm(const mbot_lcm_msgs::forklift_status_t& m) {
  if (!std::isfinite(m.height_mm) || !std::isfinite(m.target_mm) || !std::isfinite(m.load) ||
      !std::isfinite(m.lifted_n))
    throw MessageError("FORKLIFT_STATUS: non-finite height or load");
  ForkliftStatus s;
  s.height_mm = m.height_mm;
  s.target_mm = s.setpoint_mm = m.target_mm;
  s.moving = m.moving;
  s.load = m.load;
  s.lifted_n = m.lifted_n;
  s.temperature_c = m.temperature_c;
  s.sync_error_mm = m.sync_error_mm;
  s.out_of_sync = m.out_of_sync;
  s.sync_corrections = m.sync_corrections;
  s.fault = m.fault;
  s.error = m.error;
  return s;
}

FrameResult from_lcm(const mbot_lcm_msgs::pallet_detections_t& m) {
  if (m.num < 0 || static_cast<size_t>(m.num) != m.detections.size())
    throw MessageError("PALLET_DETECTIONS: num does not match the detections");
  FrameResult r;
  r.rejected = m.rejected;
  for (const auto& d : m.detections) {
    if (!std::isfinite(d.x_robot) || !std::isfinite(d.y_robot) || !std::isfinite(d.theta_robot) ||
        !std::isfinite(d.z) || !std::isfinite(d.range_m))
      throw MessageError("PALLET_DETECTIONS: a non-finite pose or range");
    if (d.num_tags < 0 || static_cast<size_t>(d.num_tags) != d.tag_ids.size())
      throw MessageError("PALLET_DETECTIONS: num_tags does not match the tag IDs");
    PalletObservation o;
    o.pallet_id = d.pallet_id;
    o.face = d.face;
    o.in_robot = {d.x_robot, d.y_robot, d.theta_robot};
    o.z = d.z;
    for (int k = 0; k < 9; ++k) o.cov(k / 3, k % 3) = d.cov[k];
    o.tag_ids = d.tag_ids;
    o.reliable = d.reliable;
    o.range_m = d.range_m;
    for (int id : d.tag_ids) {
      TagDetection t;
      t.id = id;
      r.tags.push_back(t);
    }
    r.pallets.push_back(std::move(o));
  }
  return r;
}

}  // namespace mbot::forklift
