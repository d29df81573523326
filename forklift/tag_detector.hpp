// AprilTag detection (the Debian apriltag library) and tag poses (OpenCV solvePnP with
// IPPE_SQUARE), with both pose solutions kept: a small or distant tag seen nearly face-on has
// two poses that reproject almost equally well (the "tag flip"). The ambiguity is resolved by
// reprojection error when it is clear, else by a prior: the tag's expected normal (pallet faces
// are vertical), or the pose of the other tag of a nested pair. False positives are rejected by
// the expected-ID list and the decision margin.
//
// Tag frame (the library's): origin at the centre, x right, y down, z into the tag, as seen
// from the front; the camera frame x right, y down, z forward.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mbot::forklift {

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;  ///< OpenCV order (k1, k2, p1, p2[, k3]); empty = none
  int width = 0, height = 0;       ///< 0 = not given
  bool valid() const { return fx > 0 && fy > 0; }
};
/// Reads the camera YAML of `./mbot calibrate camera` (OpenCV's camera_matrix,
/// distortion_coefficients, image_width, image_height). Throws std::runtime_error naming the
/// file and what is missing.
Intrinsics load_intrinsics(const std::string& path);
void save_intrinsics(const std::string& path, const Intrinsics& k, double rms_px, int images);
/// "fx,fy,cx,cy" -> intrinsics; throws std::invalid_argument.
Intrinsics parse_intrinsics(const std::string& text);

/// An image file as 8-bit gray (row-major, stride = width), decoded by OpenCV (libjpeg-turbo,
/// libpng, ...). Throws std::runtime_error naming the file when it cannot be read.
struct GrayImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;
};
GrayImage load_gray(const std::string& path);

struct DetectorOptions {
  std::string family = "tagCustom48h12";
  double decimate = 2.0;
  int threads = 1;
  double sigma = 0.0;  ///< Gaussian blur before the quad search
  bool refine_edges = true;
  double sharpening = 0.25;       ///< decode sharpening
  double min_margin = 15.0;       ///< decision margin below this is a rejection
  int max_hamming = 1;            ///< bits corrected at most
  std::vector<int> expected_ids;  ///< empty = any ID of the family
};

/// The black border's share of the printed width (width_at_border / total_width): 6/10 for
/// tagCustom48h12, 8/10 for tag36h11. Throws std::invalid_argument for an unknown family.
double tag_border_fraction(const std::string& family);

/// Names of the families the library has ("tag36h11", "tagCustom48h12", ...).
const std::vector<std::string>& tag_families();

struct TagPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< tag -> camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      ///< tag centre in the camera frame, m
  double reprojection_px = 0.0;                     ///< RMS over the 4 corners
};

struct TagDetection {
  int id = 0;
  int hamming = 0;
  double decision_margin = 0.0;
  std::array<Eigen::Vector2d, 4> corners{
      Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
      Eigen::Vector2d::Zero()};  ///< the library's order (counter-clockwise)
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double size_m = 0.0;
  std::optional<TagPose> pose;  ///< the chosen solution (when intrinsics and size were given)
  std::optional<TagPose> alternative;  ///< the other IPPE solution
  bool ambiguous = false;  ///< the two solutions' errors were too close to choose by error alone
};

class TagDetector {
 public:
  /// Throws std::invalid_argument for an unknown family (listing the known ones).
  explicit TagDetector(const DetectorOptions& o);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;
  /// 8-bit gray image. Throws std::invalid_argument for an empty image or a stride < width.
  std::vector<TagDetection> detect(const uint8_t* gray, int width, int height, int stride);
  /// Tags inside the image quadrilateral `region` (corners in order around it), searched in
  /// that part of the image enlarged `scale` times (bilinear) without decimation, returned in
  /// the full image's coordinates: finds tags too small for the full-image search, such as a
  /// nested pair's inner tag where its outer tag was found. Adds to rejected().
  std::vector<TagDetection> detect_in(const uint8_t* gray, int width, int height, int stride,
                                      const std::array<Eigen::Vector2d, 4>& region, int scale);
  /// Detections that failed the expected IDs or the margin in the last detect().
  int rejected() const { return rejected_; }
  const DetectorOptions& options() const { return o_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  DetectorOptions o_;
  int rejected_ = 0;
};

/// Both IPPE_SQUARE solutions for the four corners of a square tag of side size_m, best first.
std::vector<TagPose> tag_pose_solutions(const std::array<Eigen::Vector2d, 4>& corners,
                                        double size_m, const Intrinsics& k);

/// Picks between the solutions: by reprojection error when the worse is at least
/// `clear_ratio` times the better; otherwise the one whose tag normal (z axis) is closest to
/// `expected_normal` (camera frame), when one is given. Sets ambiguous when error alone did
/// not decide.
void choose_pose(TagDetection& d, std::vector<TagPose> solutions,
                 const Eigen::Vector3d* expected_normal, double clear_ratio = 3.0);

/// Fills pose/alternative of every detection: size_of(id) gives the tag's side in metres (0 =
/// unknown: no pose).
void estimate_poses(std::vector<TagDetection>& tags, const Intrinsics& k,
                    const std::function<double(int)>& size_of,
                    const Eigen::Vector3d* expected_normal = nullptr);

}  // namespace mbot::forklift
