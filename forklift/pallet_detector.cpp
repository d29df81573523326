#include "forklift/pallet_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>

namespace mbot::forklift {
namespace {

// Expected error of a tag position (eval tags, docs/forklift.md): it grows with the square of
// the range over the tag's border size.
double position_sigma(double range, double border_m) {
  return 0.0005 + 0.0004 * range * range / border_m;
}
constexpr double kCornerNoisePx = 0.1;

Eigen::Vector2d project(const Eigen::Vector3d& in_robot, const CameraModel& cam,
                        const Intrinsics& k) {
  const Eigen::Vector3d c = cam.rotation().transpose() * (in_robot - cam.position());
  return {k.fx * c.x() / c.z() + k.cx, k.fy * c.y() / c.z() + k.cy};
}

// The image quadrilateral of the square of half-width `half` (in units of the tag border's
// half-width) at a detected tag's centre, through the homography of its corners.
std::array<Eigen::Vector2d, 4> centre_region(const TagDetection& t, double half) {
  const std::vector<cv::Point2f> unit{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  std::vector<cv::Point2f> image, out;
  for (const auto& c : t.corners)
    image.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  const cv::Mat H = cv::getPerspectiveTransform(unit, image);
  std::vector<cv::Point2f> in;
  for (const auto& u : unit) in.emplace_back(u * static_cast<float>(half));
  cv::perspectiveTransform(in, out, H);
  std::array<Eigen::Vector2d, 4> r;
  for (size_t i = 0; i < 4; ++i) r[i] = {out[i].x, out[i].y};
  return r;
}

double mean_side_px(const TagDetection& t) {
  double s = 0;
  for (size_t i = 0; i < 4; ++i) s += (t.corners[i] - t.corners[(i + 1) % 4]).norm();
  return s / 4;
}

}  // namespace

settings::Fields pallet_detector_fields(PalletDetectorOptions& o) {
  settings::Fields f;
  f.text("family", o.tags.family, "--family", "tag family")
      .num("decimate", o.tags.decimate, "--decimate", "quad decimation", 1, 16)
      .num("threads", o.tags.threads, "--threads", "detector threads", 1, 64)
      .num("sigma", o.tags.sigma, "", "Gaussian blur before the quad search", 0, 10)
      .flag("refine_edges", o.tags.refine_edges, "", "refine quad edges")
      .num("sharpening", o.tags.sharpening, "", "decode sharpening", 0, 10)
      .num("min_margin", o.tags.min_margin, "--min-margin", "decision margin below this is refused",
           0, 1000)
      .num("max_hamming", o.tags.max_hamming, "", "bit errors corrected at most", 0, 3)
      .num("max_range_m", o.max_range_m, "", "m: tags further away are ignored", 0.05, 100)
      .num("max_reprojection_px", o.max_reprojection_px, "", "px: worse tag poses are ignored",
           0.01, 100)
      .num("gate_m", o.gate_m, "", "m: an observation this far from its track restarts it", 0.01,
           100)
      .num("pallets", o.pallets, "--pallets", "pallets 1..N with the default tags", 1, 1000)
      .num("nested_px", o.nested_px, "",
           "px: an inner tag's border enlarged to this for the second search (0 = none)", 0, 400);
  return f;
}

Eigen::Matrix3d UprightTagPose::rotation() const {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
  return R;
}

UprightTagPose fit_upright(const std::array<Eigen::Vector2d, 4>& corners, double s,
                           const Intrinsics& k, const CameraModel& cam,
                           const Eigen::Isometry3d& init) {
  const Eigen::Vector3d obj[4] = {
      {-s / 2, s / 2, 0}, {s / 2, s / 2, 0}, {s / 2, -s / 2, 0}, {-s / 2, -s / 2, 0}};
  UprightTagPose p;
  p.t = init.translation();
  const Eigen::Vector3d z = init.linear().col(2);
  p.yaw = std::atan2(z.y(), z.x());
  auto residual = [&](const UprightTagPose& q) {
    Eigen::Matrix<double, 8, 1> r;
    const Eigen::Matrix3d R = q.rotation();
    for (int i = 0; i < 4; ++i)
      r.segment<2>(2 * i) = project(R * obj[i] + q.t, cam, k) - corners[static_cast<size_t>(i)];
    return r;
  };
  double lambda = 1e-3;
  Eigen::Matrix<double, 8, 1> r = residual(p);
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix<double, 8, 4> J;
    for (int j = 0; j < 4; ++j) {
      UprightTagPose q = p;
      const double h = 1e-6;
      if (j < 3)
        q.t(j) += h;
      else
        q.yaw += h;
      J.col(j) = (residual(q) - r) / h;
    }
    Eigen::Matrix4d A = J.transpose() * J;
    A.diagonal() *= 1.0 + lambda;
    const Eigen::Vector4d d = A.ldlt().solve(-J.transpose() * r);
    UprightTagPose q = p;
    q.t += d.head<3>();
    q.yaw += d(3);
    const Eigen::Matrix<double, 8, 1> rq = residual(q);
    if (rq.squaredNorm() < r.squaredNorm()) {
      p = q, r = rq, lambda *= 0.3;
      if (d.norm() < 1e-9) break;
    } else {
      lambda *= 10;
    }
  }
  p.yaw = wrap_angle(p.yaw);
  p.rms_px = std::sqrt(r.squaredNorm() / 4.0);
  return p;
}

PalletTagTable default_pallet_table(int n) {
  PalletTagTable t;
  for (int id = 1; id <= n; ++id) {
    PalletGeometry g;
    g.default_tags(id);
    t.add(id, g);
  }
  return t;
}

PalletDetector::PalletDetector(const PalletDetectorOptions& o, PalletTagTable table,
                               const CameraModel& camera, const Intrinsics& k)
    : o_(o), table_(std::move(table)), camera_(camera), k_(k), det_([&] {
        DetectorOptions d = o.tags;
        if (d.expected_ids.empty()) d.expected_ids = table_.ids();
        return d;
      }()) {}

Eigen::Isometry3d PalletDetector::tag_in_robot(const TagPose& p) const {
  Eigen::Isometry3d cam = Eigen::Isometry3d::Identity();
  cam.linear() = camera_.rotation();
  cam.translation() = camera_.position();
  Eigen::Isometry3d tag = Eigen::Isometry3d::Identity();
  tag.linear() = p.R;
  tag.translation() = p.t;
  return cam * tag;
}

std::optional<UprightTagPose> PalletDetector::upright_pose(TagDetection& t,
                                                           double& yaw_sigma) const {
  const Eigen::Matrix3d Rc = camera_.rotation();
  // Both IPPE solutions, each refitted upright (pallet faces are vertical): the better one is
  // the pose; how much worse the other is says how well the yaw is known (face-on, the two
  // are alike and the yaw is uncertain by about their difference).
  const auto sols = tag_pose_solutions(t.corners, t.size_m, k_);
  if (sols.empty()) return std::nullopt;
  std::vector<UprightTagPose> fits;
  for (const auto& so : sols)
    fits.push_back(fit_upright(t.corners, t.size_m, k_, camera_, tag_in_robot(so)));
  std::sort(fits.begin(), fits.end(),
            [](const auto& x, const auto& y) { return x.rms_px < y.rms_px; });
  const UprightTagPose& best = fits[0];
  yaw_sigma = 0.003;
  if (fits.size() > 1) {
    const double delta = std::abs(angle_diff(fits[1].yaw, best.yaw));
    const double gap =
        std::sqrt(std::max(fits[1].rms_px * fits[1].rms_px - best.rms_px * best.rms_px, 1e-12));
    yaw_sigma = std::clamp(delta * kCornerNoisePx / gap, 0.003, std::max(0.003, delta / 2));
    t.ambiguous = gap < 2 * kCornerNoisePx;
  }
  // The chosen pose back in the camera frame (what MBOT_APRILTAG_ARRAY carries).
  const Eigen::Matrix3d Rc_t = Rc.transpose() * best.rotation();
  TagPose chosen{Rc_t, Rc.transpose() * (best.t - camera_.position()), best.rms_px};
  t.pose = chosen;
  t.alternative.reset();
  if (fits.size() > 1) {
    t.alternative = TagPose{Rc.transpose() * fits[1].rotation(),
                            Rc.transpose() * (fits[1].t - camera_.position()), fits[1].rms_px};
  }
  if (best.rms_px > o_.max_reprojection_px || t.pose->t.norm() > o_.max_range_m)
    return std::nullopt;
  return best;
}

int PalletDetector::find_inner_tags(const uint8_t* gray, int width, int height, int stride,
                                    std::vector<TagDetection>& tags) {
  if (o_.nested_px <= 0) return 0;
  const double border = tag_border_fraction(o_.tags.family);
  std::set<int> seen;
  for (const auto& t : tags) seen.insert(t.id);
  int rejected = 0;
  const size_t n = tags.size();
  for (size_t i = 0; i < n; ++i) {
    const auto on = table_.find(tags[i].id);
    const int inner_id = tags[i].id / 10;
    if (!on || !on->outer || seen.count(inner_id)) continue;
    const PalletGeometry& g = table_.geometry(on->pallet_id);
    const double ratio = g.inner_tag_m / g.outer_tag_m;
    // The inner tag with half of its white ring around it (the quad search needs the contrast).
    const auto region = centre_region(tags[i], 1.5 * ratio / border);
    const double side = mean_side_px(tags[i]) * ratio;
    const int scale = std::clamp(static_cast<int>(std::ceil(o_.nested_px / side)), 1, 8);
    const int before = det_.rejected();
    for (auto& f : det_.detect_in(gray, width, height, stride, region, scale)) {
      if (f.id != inner_id) continue;
      tags.push_back(f);
      seen.insert(inner_id);
      break;
    }
    rejected += det_.rejected() - before;
  }
  return rejected;
}

FrameResult PalletDetector::process(const uint8_t* gray, int width, int height, int stride) {
  FrameResult r;
  r.tags = det_.detect(gray, width, height, stride);
  r.rejected = det_.rejected();
  r.rejected += find_inner_tags(gray, width, height, stride, r.tags);
  const double border = tag_border_fraction(o_.tags.family);
  struct Acc {
    double w = 0, x = 0, y = 0, c = 0, s = 0, z = 0, wyaw = 0, best_w = 0, range = 1e9;
    int face = 0;
    std::vector<int> ids;
    std::map<int, int> faces_seen;  // face -> bit 1 inner, 2 outer
  };
  std::map<int, Acc> acc;
  std::vector<TagDetection> kept;
  for (auto& t : r.tags) {
    const auto on = table_.find(t.id);
    if (!on) {
      ++r.rejected;
      continue;
    }
    t.size_m = on->size_m * border;
    double yaw_sigma = 0.0;
    const auto fit = upright_pose(t, yaw_sigma);
    if (!fit) {
      ++r.rejected;
      continue;
    }
    const UprightTagPose& best = *fit;
    Eigen::Isometry3d tag_r = Eigen::Isometry3d::Identity();
    tag_r.linear() = best.rotation();
    tag_r.translation() = best.t;
    const Eigen::Isometry3d P = pallet_from_tag(tag_r, table_.geometry(on->pallet_id), on->face);
    const double range = t.pose->t.norm();
    // The yaw cannot be known better than a face-on tag's perspective allows: its left and
    // right edges' heights differ by h * w * sin(yaw) / Z pixels.
    const double yaw_floor = kCornerNoisePx * 0.7 * range * range / (k_.fx * t.size_m * t.size_m);
    const double sp = position_sigma(range, t.size_m), sy = std::max(yaw_sigma, yaw_floor);
    const double w = 1.0 / (sp * sp), wy = 1.0 / (sy * sy);
    const double yaw = std::atan2(P.linear()(1, 0), P.linear()(0, 0));
    Acc& a = acc[on->pallet_id];
    a.w += w, a.x += w * P.translation().x(), a.y += w * P.translation().y(),
        a.z += w * P.translation().z();
    a.wyaw += wy, a.c += wy * std::cos(yaw), a.s += wy * std::sin(yaw);
    if (w > a.best_w) a.best_w = w, a.face = on->face;
    a.range = std::min(a.range, range);
    a.ids.push_back(t.id);
    a.faces_seen[on->face] |= on->outer ? 2 : 1;
    kept.push_back(t);
  }
  r.tags = std::move(kept);
  for (const auto& [id, a] : acc) {
    PalletObservation o;
    o.pallet_id = id;
    o.face = a.face;
    o.in_robot = {a.x / a.w, a.y / a.w, std::atan2(a.s, a.c)};
    o.z = a.z / a.w;
    o.cov = Eigen::Vector3d(1 / a.w, 1 / a.w, 1 / a.wyaw).asDiagonal();
    o.tag_ids = a.ids;
    o.range_m = a.range;
    for (const auto& [face, bits] : a.faces_seen) o.reliable = o.reliable || bits == 3;
    r.pallets.push_back(o);
  }
  return r;
}

const TrackedPallet& PalletTracker::update(const PalletObservation& o, const Pose2& robot,
                                           int64_t utime) {
  const Pose2 z = compose(robot, o.in_robot);
  // The observation's covariance rotated into the map frame (x, y); yaw unchanged.
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  Eigen::Matrix3d Rm = Eigen::Matrix3d::Identity();
  Rm.topLeftCorner<2, 2>() << c, -s, s, c;
  const Eigen::Matrix3d Rz = Rm * o.cov * Rm.transpose();
  auto it = tracks_.find(o.pallet_id);
  if (it == tracks_.end() || std::hypot(z.x - it->second.pose.x, z.y - it->second.pose.y) > gate_) {
    if (it != tracks_.end()) ++restarts_;
    TrackedPallet t;
    t.pallet_id = o.pallet_id;
    t.pose = z;
    t.cov = Rz;
    t.updates = 1;
    t.last_utime = utime;
    t.reliable = o.reliable;
    t.tag_ids = o.tag_ids;
    return tracks_[o.pallet_id] = t;
  }
  TrackedPallet& t = it->second;
  const Eigen::Matrix3d K = t.cov * (t.cov + Rz).inverse();
  Eigen::Vector3d innov(z.x - t.pose.x, z.y - t.pose.y, angle_diff(z.theta, t.pose.theta));
  const Eigen::Vector3d d = K * innov;
  t.pose = {t.pose.x + d.x(), t.pose.y + d.y(), wrap_angle(t.pose.theta + d.z())};
  t.cov = (Eigen::Matrix3d::Identity() - K) * t.cov;
  ++t.updates;
  t.last_utime = utime;
  t.reliable = o.reliable;
  t.tag_ids = o.tag_ids;
  return t;
}

}  // namespace mbot::forklift
