// Pallets from camera frames: tags (TagDetector), each tag's pose through the camera's mounting
// into the robot frame, each tag's pallet pose (pallet.hpp's geometry), the tags of one pallet
// fused with weights that fall with range and grow with tag size; the nested pair seen together
// is the reliability zone (both sizes agree on depth). PalletTracker filters the observations
// over frames in the map frame (the robot's SLAM pose at the image's time).
// Pure library: images and poses in, observations out.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <map>
#include <optional>
#include <vector>

#include "common/geometry.hpp"
#include "common/settings.hpp"
#include "forklift/camera_model.hpp"
#include "forklift/pallet.hpp"
#include "forklift/tag_detector.hpp"

namespace mbot::forklift {

struct PalletDetectorOptions {
  DetectorOptions tags;
  double max_range_m = 6.0;          ///< tags further away are ignored
  double max_reprojection_px = 2.0;  ///< a tag pose that reprojects worse is ignored
  double gate_m = 0.3;  ///< tracker: an observation further than this restarts the track
  int pallets = 12;     ///< pallets 1..N with the default tags (when no world is given)
  /// Where an outer tag was found without its inner tag, search its centre again, enlarged so
  /// that the inner tag's border spans about nested_px pixels (0 = no second search).
  double nested_px = 40.0;
};
settings::Fields pallet_detector_fields(PalletDetectorOptions& o);

struct PalletObservation {
  int pallet_id = 0;
  int face = 0;    ///< the face most of the weight came from
  Pose2 in_robot;  ///< pallet frame in the robot frame (x forward, y left)
  double z = 0.0;  ///< pallet bottom above the floor
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();  ///< x, y, theta
  std::vector<int> tag_ids;
  bool reliable = false;  ///< a nested pair (both sizes) seen
  double range_m = 0.0;
};

struct FrameResult {
  std::vector<TagDetection> tags;  ///< poses in the camera frame
  std::vector<PalletObservation> pallets;
  int rejected = 0;  ///< detections refused (ID, margin, reprojection, range)
};

/// A tag's pose on a vertical face: (x, y, z) in the robot frame and the yaw of its normal (z
/// axis, horizontal); the tag's y axis points down. Fitted to the corners by Gauss-Newton from
/// an initial pose (the vertical-face constraint removes the tilt that a free pose gets wrong).
struct UprightTagPose {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double rms_px = 0.0;
  Eigen::Matrix3d rotation() const;  ///< tag -> robot
};
UprightTagPose fit_upright(const std::array<Eigen::Vector2d, 4>& corners, double border_m,
                           const Intrinsics& k, const CameraModel& cam,
                           const Eigen::Isometry3d& initial_in_robot);

class PalletDetector {
 public:
  PalletDetector(const PalletDetectorOptions& o, PalletTagTable table, const CameraModel& camera,
                 const Intrinsics& k);
  FrameResult process(const uint8_t* gray, int width, int height, int stride);
  /// A tag's pose in the robot frame.
  Eigen::Isometry3d tag_in_robot(const TagPose& p) const;
  const PalletTagTable& table() const { return table_; }

 private:
  /// The tag's pose refitted upright from both IPPE solutions (sets t.pose, t.alternative,
  /// t.ambiguous) and its yaw uncertainty; nullopt when it is to be refused.
  std::optional<UprightTagPose> upright_pose(TagDetection& t, double& yaw_sigma) const;
  /// Appends the inner tags found by searching the centres of outer tags found alone; returns
  /// the detections refused there.
  int find_inner_tags(const uint8_t* gray, int width, int height, int stride,
                      std::vector<TagDetection>& tags);
  PalletDetectorOptions o_;
  PalletTagTable table_;
  CameraModel camera_;
  Intrinsics k_;
  TagDetector det_;
};

/// The default pallets 1..n (geometry defaults, default tags).
PalletTagTable default_pallet_table(int n);

struct TrackedPallet {
  int pallet_id = 0;
  Pose2 pose;  ///< map frame
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();
  int updates = 0;
  int64_t last_utime = 0;
  bool reliable = false;
  std::vector<int> tag_ids;
};

class PalletTracker {
 public:
  explicit PalletTracker(double gate_m = 0.3) : gate_(gate_m) {}
  /// One observation with the robot's map pose at the image's time.
  const TrackedPallet& update(const PalletObservation& o, const Pose2& robot_in_map, int64_t utime);
  const std::map<int, TrackedPallet>& tracks() const { return tracks_; }
  int restarts() const { return restarts_; }

 private:
  double gate_;
  std::map<int, TrackedPallet> tracks_;
  int restarts_ = 0;
};

}  // namespace mbot::forklift
