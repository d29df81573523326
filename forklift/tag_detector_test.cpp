#include "forklift/tag_detector.hpp"

#include <apriltag/common/image_u8.h>
#include <apriltag/common/pjpeg.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>

namespace mbot::forklift {
namespace {

const std::string kPhotos = std::string(MBOT_SHARED_DIR) + "/data/apriltag/photos_apriltag36h11/";

/// A JPEG as the AprilTag library's own test decodes it (pjpeg: trusted files only; load_gray,
/// for any file, does not use it).
GrayImage library_decoded(const std::string& path) {
  int err = 0;
  pjpeg_t* pj = pjpeg_create_from_file(path.c_str(), 0, &err);
  if (!pj) return {};
  image_u8_t* im = pjpeg_to_u8_baseline(pj);
  GrayImage g;
  g.width = im->width, g.height = im->height;
  for (int y = 0; y < g.height; ++y)
    g.pixels.insert(g.pixels.end(), im->buf + y * im->stride, im->buf + y * im->stride + g.width);
  image_u8_destroy(im);
  pjpeg_destroy(pj);
  return g;
}

// load_gray (libjpeg-turbo, float IDCT) against the library's decoder on its photos: the same
// size, every pixel within one grey level, and few of them off at all.
TEST(LoadGray, DecodesJpegsAsTheLibrarysDecoderToOneGreyLevel) {
  for (const char* name :
       {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c", "34139872896_defdb2f8d9_c"}) {
    const GrayImage ours = load_gray(kPhotos + name + ".jpg");
    const GrayImage ref = library_decoded(kPhotos + name + ".jpg");
    ASSERT_EQ(ours.width, ref.width) << name;
    ASSERT_EQ(ours.height, ref.height) << name;
    ASSERT_EQ(ours.pixels.size(), ref.pixels.size()) << name;
    size_t off = 0;
    int worst = 0;
    for (size_t i = 0; i < ours.pixels.size(); ++i) {
      const int d = std::abs(ours.pixels[i] - ref.pixels[i]);
      off += d != 0;
      worst = std::max(worst, d);
    }
    EXPECT_LE(worst, 1) << name;
    EXPECT_LT(off, ours.pixels.size() / 100) << name;
  }
}

struct RefTag {
  int id;
  std::array<Eigen::Vector2d, 4> c;
};
std::vector<RefTag> read_reference(const std::string& path) {
  std::ifstream f(path);
  std::vector<RefTag> out;
  std::string line;
  const std::regex num(R"([-+]?[0-9]*\.?[0-9]+)");
  while (std::getline(f, line)) {
    std::vector<double> v;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), num);
         it != std::sregex_iterator(); ++it)
      v.push_back(std::stod(it->str()));
    if (v.size() != 9) continue;
    RefTag t{static_cast<int>(v[0]), {}};
    for (int k = 0; k < 4; ++k) t.c[static_cast<size_t>(k)] = {v[1 + 2 * k], v[2 + 2 * k]};
    out.push_back(t);
  }
  return out;
}

// The AprilTag library's own test: its photos decoded by its own JPEG decoder (pjpeg), as the
// corner lists were made, and the lists (quad_decimate 1, no edge refinement), each coordinate
// within 0.1 px. The lists come from a later upstream revision
// than Debian 12's apriltag 3.3.0: with 3.3.0 all 47 tags are found with their IDs, 45 within
// 0.1 px and the other two within 0.106 and 0.140 px so two may miss 0.1 but none may miss 0.15.
// (The pixels matter: from libjpeg-turbo's, which load_gray gives and which differ from pjpeg's
// by one grey level in 1% of the pixels, three tags miss 0.1 and one needs 2 bit errors.)
TEST(TagDetector, MatchesTheLibrarysReferenceCornersOnRealPhotos) {
  DetectorOptions o;
  o.family = "tag36h11";
  o.decimate = 1.0;
  o.refine_edges = false;
  o.min_margin = 0.0;
  TagDetector det(o);
  int matched = 0;
  for (const char* name :
       {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c", "34139872896_defdb2f8d9_c"}) {
    const GrayImage im = library_decoded(kPhotos + name + ".jpg");
    const auto ref = read_reference(kPhotos + name + ".txt");
    ASSERT_FALSE(ref.empty()) << name;
    const auto tags = det.detect(im.pixels.data(), im.width, im.height, im.width);
    EXPECT_EQ(tags.size(), ref.size()) << name;
    for (const auto& r : ref) {
      double best = 1e9;
      for (const auto& t : tags) {
        if (t.id != r.id) continue;
        double worst = 0;
        // The library's own criterion: each coordinate within 0.1 px.
        for (size_t k = 0; k < 4; ++k)
          worst = std::max(worst, (t.corners[k] - r.c[k]).cwiseAbs().maxCoeff());
        best = std::min(best, worst);
      }
      EXPECT_LT(best, 0.15) << name << " tag at " << r.c[0].transpose();
      matched += best < 0.1;
    }
  }
  EXPECT_GE(matched, 12 + 25 + 10 - 2);
}

TEST(TagDetector, FindsTheSingleTagPhoto) {
  DetectorOptions o;
  o.family = "tag36h11";
  TagDetector det(o);
  const cv::Mat im = cv::imread(kPhotos + "tag1_640_480.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(im.empty());
  const auto tags = det.detect(im.data, im.cols, im.rows, static_cast<int>(im.step));
  ASSERT_EQ(tags.size(), 1u);
  EXPECT_EQ(tags[0].id, 1);
  EXPECT_GT(tags[0].decision_margin, 30.0);
}

TEST(TagDetector, RefusesUnknownFamiliesAndBadImages) {
  DetectorOptions o;
  o.family = "tag99h99";
  try {
    TagDetector det(o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tagCustom48h12"), std::string::npos) << e.what();
  }
  TagDetector det(DetectorOptions{});
  std::vector<uint8_t> px(100, 128);
  EXPECT_THROW(det.detect(px.data(), 10, 10, 5), std::invalid_argument);
  EXPECT_THROW(det.detect(nullptr, 10, 10, 10), std::invalid_argument);
  EXPECT_TRUE(det.detect(px.data(), 10, 10, 10).empty());
  EXPECT_THROW(parse_intrinsics("600,600,320"), std::invalid_argument);
  EXPECT_THROW(parse_intrinsics("-1,600,320,240"), std::invalid_argument);
  EXPECT_THROW(load_intrinsics("/nonexistent/camera.yaml"), std::runtime_error);
}

// Corners of a tag of side s at pose (R, t) in a pinhole camera.
std::array<Eigen::Vector2d, 4> project(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double s,
                                       const Intrinsics& k) {
  const Eigen::Vector3d obj[4] = {
      {-s / 2, s / 2, 0}, {s / 2, s / 2, 0}, {s / 2, -s / 2, 0}, {-s / 2, -s / 2, 0}};
  std::array<Eigen::Vector2d, 4> c;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = R * obj[i] + t;
    c[static_cast<size_t>(i)] = {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
  }
  return c;
}

TEST(TagPose, RecoversAPoseFromExactCorners) {
  Intrinsics k{1066.0, 1066.0, 640.0, 360.0, {}, 1280, 720};
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d t(0.1, -0.05, 0.8);
  const auto sols = tag_pose_solutions(project(R, t, 0.054, k), 0.054, k);
  ASSERT_EQ(sols.size(), 2u);
  EXPECT_LT((sols[0].t - t).norm(), 1e-6);
  EXPECT_LT((sols[0].R - R).norm(), 1e-6);
  EXPECT_LT(sols[0].reprojection_px, 1e-6);
  EXPECT_GT(sols[1].reprojection_px, 0.3) << "the flipped pose reprojects worse";
  EXPECT_GT((sols[1].R - R).norm(), 0.3);
}

TEST(TagPose, ResolvesTheFlipOfADistantTagWithTheExpectedNormal) {
  // A small tag 2 m away turned 10 deg about the vertical, with 0.3 px of corner noise: the
  // two solutions (yaw +10 and about -10) reproject nearly alike.
  Intrinsics k{1066.0, 1066.0, 640.0, 360.0, {}, 1280, 720};
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d t(0.0, 0.05, 2.0);
  auto c = project(R, t, 0.054, k);
  c[0] += Eigen::Vector2d(0.3, -0.2);
  c[2] += Eigen::Vector2d(-0.2, 0.3);
  TagDetection d;
  d.corners = c;
  const Eigen::Vector3d normal = R.col(2);  // e.g. from the pallet's other tags or the map
  choose_pose(d, tag_pose_solutions(c, 0.054, k), &normal);
  ASSERT_TRUE(d.pose && d.alternative);
  EXPECT_TRUE(d.ambiguous);
  const double yaw = std::atan2(d.pose->R(0, 2), d.pose->R(2, 2)) * 180 / M_PI;
  const double alt = std::atan2(d.alternative->R(0, 2), d.alternative->R(2, 2)) * 180 / M_PI;
  EXPECT_NEAR(yaw, 10.0, 4.0);
  EXPECT_LT(alt, 5.0) << "the alternative is the flip";
  // Without a prior the error decides, and it is flagged.
  TagDetection e;
  e.corners = c;
  choose_pose(e, tag_pose_solutions(c, 0.054, k), nullptr);
  EXPECT_TRUE(e.ambiguous);
}

}  // namespace
}  // namespace mbot::forklift
