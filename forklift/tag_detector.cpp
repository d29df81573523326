#include "forklift/tag_detector.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mbot::forklift {
namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};
const std::vector<FamilyEntry>& family_table() {
  static const std::vector<FamilyEntry> t = {
      {"tag16h5", tag16h5_create, tag16h5_destroy},
      {"tag25h9", tag25h9_create, tag25h9_destroy},
      {"tag36h10", tag36h10_create, tag36h10_destroy},
      {"tag36h11", tag36h11_create, tag36h11_destroy},
      {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
      {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
      {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
      {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
      {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
  };
  return t;
}

cv::Mat camera_matrix(const Intrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

}  // namespace

const std::vector<std::string>& tag_families() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& e : family_table()) n.push_back(e.name);
    return n;
  }();
  return names;
}

double tag_border_fraction(const std::string& family) {
  for (const auto& e : family_table()) {
    if (family == e.name) {
      apriltag_family_t* f = e.create();
      const double r = static_cast<double>(f->width_at_border) / f->total_width;
      e.destroy(f);
      return r;
    }
  }
  throw std::invalid_argument(
      fmt::format("unknown tag family '{}' (one of: {})", family, fmt::join(tag_families(), ", ")));
}

Intrinsics parse_intrinsics(const std::string& text) {
  Intrinsics k;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf", &k.fx, &k.fy, &k.cx, &k.cy) != 4 || !k.valid() ||
      !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    throw std::invalid_argument("intrinsics '" + text + "': want fx,fy,cx,cy with fx, fy > 0");
  }
  return k;
}

void save_intrinsics(const std::string& path, const Intrinsics& k, double rms_px, int images) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot write");
  fs << "image_width" << k.width << "image_height" << k.height << "camera_matrix"
     << camera_matrix(k);
  cv::Mat D(1, static_cast<int>(k.distortion.size()), CV_64F);
  for (size_t i = 0; i < k.distortion.size(); ++i)
    D.at<double>(static_cast<int>(i)) = k.distortion[i];
  fs << "distortion_coefficients" << D << "rms_reprojection_px" << rms_px << "images" << images;
}

struct TagDetector::Impl {
  apriltag_family_t* family = nullptr;
  void (*destroy)(apriltag_family_t*) = nullptr;
  apriltag_detector_t* td = nullptr;
};

TagDetector::TagDetector(const DetectorOptions& o) : impl_(std::make_unique<Impl>()), o_(o) {
  for (const auto& e : family_table()) {
    if (o.family == e.name) {
      impl_->family = e.create();
      impl_->destroy = e.destroy;
    }
  }
  if (!impl_->family) {
    throw std::invalid_argument(fmt::format("unknown tag family '{}' (one of: {})", o.family,
                                            fmt::join(tag_families(), ", ")));
  }
  if (!(o.decimate >= 1.0) || o.threads < 1)
    throw std::invalid_argument("tag detector: decimate >= 1 and threads >= 1");
  impl_->td = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->td, impl_->family, std::clamp(o.max_hamming, 0, 3));
  impl_->td->quad_decimate = static_cast<float>(o.decimate);
  impl_->td->quad_sigma = static_cast<float>(o.sigma);
  impl_->td->nthreads = o.threads;
  impl_->td->refine_edges = o.refine_edges;
  impl_->td->decode_sharpening = o.sharpening;
}

TagDetector::~TagDetector() {
  if (impl_->td) apriltag_detector_destroy(impl_->td);
  if (impl_->family) impl_->destroy(impl_->family);
}

std::vector<TagDetection> TagDetector::detect(const uint8_t* gray, int width, int height,
                                              int stride) {
  if (!gray || width <= 0 || height <= 0 || stride < width) {
    throw std::invalid_argument(
        fmt::format("tag detector: bad image {}x{} stride {}", width, height, stride));
  }
  image_u8_t im{width, height, stride, const_cast<uint8_t*>(gray)};
  zarray_t* dets = apriltag_detector_detect(impl_->td, &im);
  std::vector<TagDetection> out;
  rejected_ = 0;
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(dets, i, &d);
    const bool expected =
        o_.expected_ids.empty() ||
        std::find(o_.expected_ids.begin(), o_.expected_ids.end(), d->id) != o_.expected_ids.end();
    if (!expected || d->decision_margin < o_.min_margin) {
      ++rejected_;
      continue;
    }
    TagDetection t;
    t.id = d->id;
    t.hamming = d->hamming;
    t.decision_margin = d->decision_margin;
    for (int k = 0; k < 4; ++k) t.corners[static_cast<size_t>(k)] = {d->p[k][0], d->p[k][1]};
    t.center = {d->c[0], d->c[1]};
    out.push_back(t);
  }
  apriltag_detections_destroy(dets);
  return out;
}

std::vector<TagPose> tag_pose_solutions(const std::array<Eigen::Vector2d, 4>& corners, double s,
                                        const Intrinsics& k) {
  // IPPE_SQUARE's object points, which are the library's corner order in the tag frame.
  const std::vector<cv::Point3d> obj = {
      {-s / 2, s / 2, 0}, {s / 2, s / 2, 0}, {s / 2, -s / 2, 0}, {-s / 2, -s / 2, 0}};
  std::vector<cv::Point2d> img;
  for (const auto& c : corners) img.emplace_back(c.x(), c.y());
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat errs;
  const cv::Mat K = camera_matrix(k);
  const cv::Mat D = k.distortion.empty() ? cv::Mat() : cv::Mat(k.distortion, true);
  cv::solvePnPGeneric(obj, img, K, D, rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE, cv::noArray(),
                      cv::noArray(), errs);
  std::vector<TagPose> out;
  for (size_t i = 0; i < rvecs.size(); ++i) {
    cv::Mat R;
    cv::Rodrigues(rvecs[i], R);
    TagPose p;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) p.R(r, c) = R.at<double>(r, c);
      p.t(r) = tvecs[i].at<double>(r);
    }
    p.reprojection_px = errs.empty() ? 0.0 : errs.at<double>(static_cast<int>(i));
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const TagPose& a, const TagPose& b) {
    return a.reprojection_px < b.reprojection_px;
  });
  return out;
}

void choose_pose(TagDetection& d, std::vector<TagPose> sol, const Eigen::Vector3d* normal,
                 double clear_ratio) {
  d.pose.reset();
  d.alternative.reset();
  d.ambiguous = false;
  if (sol.empty()) return;
  if (sol.size() == 1) {
    d.pose = sol[0];
    return;
  }
  const double e0 = sol[0].reprojection_px, e1 = sol[1].reprojection_px;
  const bool clear = e1 >= clear_ratio * std::max(e0, 1e-3);
  size_t pick = 0;
  if (!clear) {
    d.ambiguous = true;
    if (normal) {
      const double c0 = sol[0].R.col(2).dot(*normal), c1 = sol[1].R.col(2).dot(*normal);
      pick = c1 > c0 ? 1 : 0;
    }
  }
  d.pose = sol[pick];
  d.alternative = sol[1 - pick];
}

void estimate_poses(std::vector<TagDetection>& tags, const Intrinsics& k,
                    const std::function<double(int)>& size_of,
                    const Eigen::Vector3d* expected_normal) {
  for (auto& t : tags) {
    t.size_m = size_of(t.id);
    if (t.size_m <= 0 || !k.valid()) continue;
    choose_pose(t, tag_pose_solutions(t.corners, t.size_m, k), expected_normal);
  }
}

std::vector<TagDetection> TagDetector::detect_in(const uint8_t* gray, int width, int height,
                                                 int stride,
                                                 const std::array<Eigen::Vector2d, 4>& region,
                                                 int scale) {
  if (!gray || width <= 0 || height <= 0 || stride < width || scale < 1 || scale > 16) {
    throw std::invalid_argument(fmt::format("tag detector: bad image {}x{} stride {} or scale {}",
                                            width, height, stride, scale));
  }
  double x0 = width, y0 = height, x1 = 0, y1 = 0;
  for (const auto& p : region) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return {};
    x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  }
  const int ix0 = std::max(0, static_cast<int>(std::floor(x0)));
  const int iy0 = std::max(0, static_cast<int>(std::floor(y0)));
  const int ix1 = std::min(width, static_cast<int>(std::ceil(x1)));
  const int iy1 = std::min(height, static_cast<int>(std::ceil(y1)));
  // Too small to hold a tag, or so large that enlarging it would cost a frame's time.
  if (ix1 - ix0 < 4 || iy1 - iy0 < 4 || (ix1 - ix0) * (iy1 - iy0) * scale * scale > 1 << 20)
    return {};
  const cv::Mat full(height, width, CV_8UC1, const_cast<uint8_t*>(gray), stride);
  cv::Mat big;
  cv::resize(full(cv::Rect(ix0, iy0, ix1 - ix0, iy1 - iy0)), big, cv::Size(), scale, scale,
             cv::INTER_LINEAR);
  const float decimate = impl_->td->quad_decimate;
  const int rejected_before = rejected_;
  impl_->td->quad_decimate = 1.0f;
  std::vector<TagDetection> found =
      detect(big.data, big.cols, big.rows, static_cast<int>(big.step));
  impl_->td->quad_decimate = decimate;
  rejected_ += rejected_before;
  // Pixel edges, not centres, line up: full-image u = crop u / scale + the crop's corner.
  const Eigen::Vector2d offset(ix0, iy0);
  for (auto& t : found) {
    for (auto& c : t.corners) c = c / scale + offset;
    t.center = t.center / scale + offset;
  }
  return found;
}

}  // namespace mbot::forklift
