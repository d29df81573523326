#include "sim/camera.hpp"

#include <gtest/gtest.h>

#include <optional>

#include "forklift/pallet_detector.hpp"
#include "forklift/tag_detector.hpp"

namespace mbot::sim {
namespace {

World room() {
  World w;
  w.map = OccupancyGrid(120, 100, 0.05, -3.0, -2.5);
  for (int x = 0; x < 120; ++x) w.map.at(x, 0) = w.map.at(x, 99) = 100;
  for (int y = 0; y < 100; ++y) w.map.at(0, y) = w.map.at(119, y) = 100;
  return w;
}

PalletState pallet_ahead(double x, double y, double theta) {
  Pallet p;
  p.id = 1;
  p.pose = {x, y, theta};
  p.default_tags();
  return {p, 0.0, PalletPlace::kFloor, -1, {}};
}

// The tag centre on the pallet's -x face, in the camera frame.
Eigen::Vector3d true_tag_in_camera(const CameraRenderer& cam, const Pose2& robot,
                                   const PalletState& ps) {
  const Pallet& p = ps.spec;
  const Pose2 face = compose(p.pose, {-p.size_x / 2, 0, 0});
  const double tz = ps.z + p.tag_centre_z();
  const auto& m = cam.options().model;
  const Pose2 c = compose(robot, {m.mount_x, m.mount_y, 0});
  const double wx = face.x - c.x, wy = face.y - c.y, wz = tz - m.mount_z;
  const double rx = std::cos(robot.theta) * wx + std::sin(robot.theta) * wy,
               ry = -std::sin(robot.theta) * wx + std::cos(robot.theta) * wy;
  return m.rotation().transpose() * Eigen::Vector3d(rx, ry, wz);
}

TEST(Camera, RendersNestedTagsTheDetectorFindsWithTheirPoses) {
  const World w = room();
  CameraRenderer cam(w.map, CameraOptions{});
  const Pose2 robot{0, 0, 0};
  const auto ps = pallet_ahead(0.09 + 0.5 + 0.075, 0.0, 0.0);  // face 0.5 m ahead of the camera
  std::mt19937_64 rng(7);
  const auto img = cam.render(robot, robot, {ps}, rng);
  forklift::DetectorOptions o;
  forklift::TagDetector det(o);
  auto tags = det.detect(img.data(), 1280, 720, 1280);
  const forklift::Intrinsics ki = cam.intrinsics();
  const double border = 6.0 / 10.0;
  forklift::estimate_poses(tags, ki, [&](int id) {
    return (id >= 10 ? ps.spec.outer_tag_m : ps.spec.inner_tag_m) * border;
  });
  const Eigen::Vector3d truth = true_tag_in_camera(cam, robot, ps);
  bool outer = false, inner = false;
  for (const auto& t : tags) {
    ASSERT_TRUE(t.pose);
    const double err = (t.pose->t - truth).norm();
    std::printf(
        "tag %d: t = (%.4f %.4f %.4f), truth (%.4f %.4f %.4f), error %.1f mm, margin %.0f\n", t.id,
        t.pose->t.x(), t.pose->t.y(), t.pose->t.z(), truth.x(), truth.y(), truth.z(), err * 1000,
        t.decision_margin);
    if (t.id == 30) {
      outer = true;
      EXPECT_LT(err, 0.005);
    }
    if (t.id == 3) {
      inner = true;
      EXPECT_LT(err, 0.02);
    }
  }
  EXPECT_TRUE(outer) << "outer tag 30 (10 x the -x face's inner 3)";
  EXPECT_TRUE(inner) << "inner tag 3";
}

TEST(Camera, SameSeedSameBytes) {
  const World w = room();
  CameraRenderer cam(w.map, CameraOptions{});
  const auto ps = pallet_ahead(1.0, 0.1, 0.3);
  std::mt19937_64 a(3), b(3), c(4);
  const Pose2 s{0, 0, 0}, e{0.01, 0, 0.02};
  const auto ia = cam.render(s, e, {ps}, a), ib = cam.render(s, e, {ps}, b),
             ic = cam.render(s, e, {ps}, c);
  EXPECT_EQ(ia, ib);
  EXPECT_NE(ia, ic);
}

TEST(Camera, RefusesBadSettings) {
  const World w = room();
  CameraOptions o;
  o.family = "tag99h1";
  EXPECT_THROW(CameraRenderer(w.map, o), std::invalid_argument);
  o = {};
  o.model.width = 0;
  EXPECT_THROW(CameraRenderer(w.map, o), std::invalid_argument);
}

}  // namespace
}  // namespace mbot::sim

namespace mbot::sim {
namespace {

// The pallet detector on rendered frames: the pallet's pose in the robot frame against the truth.
TEST(Camera, PalletDetectorFindsThePalletPoseWithinTwoCentimetresAtOneMetre) {
  const World w = room();
  CameraRenderer cam(w.map, CameraOptions{});
  forklift::PalletDetector det({}, forklift::default_pallet_table(3), cam.options().model,
                               cam.intrinsics());
  std::mt19937_64 rng(11);
  int seen = 0;
  for (double yaw_deg : {0.0, 15.0, 30.0, -40.0}) {
    const double yaw = yaw_deg * kPi / 180;
    // Pallet 1 m ahead of the camera, turned so the -x (opening) face is seen at yaw_deg.
    auto ps = pallet_ahead(0.09 + 1.0, 0.05, yaw);
    const auto img = cam.render({0, 0, 0}, {0, 0, 0}, {ps}, rng);
    const auto r = det.process(img.data(), 1280, 720, 1280);
    ASSERT_EQ(r.pallets.size(), 1u) << yaw_deg;
    const auto& o = r.pallets[0];
    EXPECT_EQ(o.pallet_id, 1);
    const double ep = std::hypot(o.in_robot.x - ps.spec.pose.x, o.in_robot.y - ps.spec.pose.y);
    const double ey = std::abs(angle_diff(o.in_robot.theta, yaw)) * 180 / kPi;
    std::printf("yaw %5.1f deg: pallet error %.1f mm, %.2f deg, tags %zu, reliable %d\n", yaw_deg,
                ep * 1000, ey, o.tag_ids.size(), o.reliable);
    EXPECT_LT(ep, 0.02) << yaw_deg;
    EXPECT_LT(ey, 2.0) << yaw_deg;
    EXPECT_NEAR(o.z, 0.0, 0.02);
    ++seen;
  }
  EXPECT_EQ(seen, 4);
}

// An outer tag found without its inner tag (decimated search, the inner one too small for it):
// the second search in the outer tag's centre finds the inner tag, at its true place.
TEST(Camera, SecondSearchInTheOuterTagsCentreFindsTheInnerTag) {
  const World w = room();
  CameraRenderer cam(w.map, CameraOptions{});
  const auto ps = pallet_ahead(0.09 + 0.7 + 0.075, 0.0, 0.0);  // face 0.7 m ahead
  std::mt19937_64 rng(5);
  const auto img = cam.render({0, 0, 0}, {0, 0, 0}, {ps}, rng);
  auto find = [](const std::vector<forklift::TagDetection>& tags, int id) {
    for (const auto& t : tags)
      if (t.id == id) return std::optional<forklift::TagDetection>(t);
    return std::optional<forklift::TagDetection>();
  };
  forklift::PalletDetectorOptions o;
  o.tags.decimate = 2.0;
  o.nested_px = 0;
  forklift::PalletDetector once(o, forklift::default_pallet_table(1), cam.options().model,
                                cam.intrinsics());
  const auto r1 = once.process(img.data(), 1280, 720, 1280);
  ASSERT_TRUE(find(r1.tags, 30)) << "the outer tag";
  ASSERT_FALSE(find(r1.tags, 3)) << "the decimated search should miss the inner tag here";
  o.nested_px = 40;
  forklift::PalletDetector twice(o, forklift::default_pallet_table(1), cam.options().model,
                                 cam.intrinsics());
  const auto r2 = twice.process(img.data(), 1280, 720, 1280);
  const auto inner = find(r2.tags, 3);
  ASSERT_TRUE(inner) << "the second search finds inner tag 3";
  EXPECT_TRUE(r2.pallets.at(0).reliable);
  ASSERT_TRUE(inner->pose);
  const double err = (inner->pose->t - true_tag_in_camera(cam, {0, 0, 0}, ps)).norm();
  std::printf("inner tag from the second search: %.1f mm from the truth\n", err * 1000);
  EXPECT_LT(err, 0.02);
}

}  // namespace
}  // namespace mbot::sim

#include "forklift/camera_calibration.hpp"

namespace mbot::sim {
namespace {

// ./mbot calibrate camera's core on checkerboards rendered by the simulated camera (noise, blur
// and exposure on): the recovered intrinsics within 1% of the camera's.
TEST(Camera, CalibrationFromRenderedCheckerboardsRecoversTheIntrinsics) {
  const World w = room();
  CameraRenderer cam(w.map, CameraOptions{});
  std::mt19937_64 rng(5);
  std::vector<forklift::GrayImage> images;
  const double tilts[][2] = {{0, 0},   {25, 0},   {-25, 0},  {0, 25},    {0, -25},
                             {20, 20}, {-20, 15}, {15, -20}, {-15, -25}, {30, 10}};
  for (size_t i = 0; i < std::size(tilts); ++i) {
    Checkerboard b;
    b.cols = 9, b.rows = 6, b.square = 0.03;
    const double dist = 0.55 + 0.05 * static_cast<double>(i % 3);
    const Eigen::Matrix3d cam_w = cam.options().model.rotation();  // robot at the origin, heading 0
    // Board centre on the optical axis, facing the camera, then tilted.
    Eigen::Matrix3d face;
    face.col(0) = cam_w.col(0), face.col(1) = cam_w.col(1), face.col(2) = cam_w.col(2);
    const Eigen::Matrix3d tilt =
        (Eigen::AngleAxisd(tilts[i][0] * M_PI / 180, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(tilts[i][1] * M_PI / 180, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    b.pose.linear() = face * tilt;
    b.pose.translation() = cam.options().model.position() + cam_w.col(2) * dist +
                           cam_w.col(0) * 0.03 * static_cast<double>(static_cast<int>(i % 3) - 1);
    const auto img = cam.render_board({0, 0, 0}, b, rng);
    images.push_back({1280, 720, img});
  }
  const auto r = forklift::calibrate_camera(images, 8, 5, 0.03);  // 9x6 squares: 8x5 inner corners
  const auto k = cam.intrinsics();
  std::printf(
      "calibration: %d images, fx %.2f (%.2f) fy %.2f (%.2f) cx %.2f (%.2f) cy %.2f (%.2f), RMS "
      "%.3f px\n",
      r.used, r.k.fx, k.fx, r.k.fy, k.fy, r.k.cx, k.cx, r.k.cy, k.cy, r.rms_px);
  EXPECT_GE(r.used, 8);
  EXPECT_LT(std::abs(r.k.fx / k.fx - 1), 0.01);
  EXPECT_LT(std::abs(r.k.fy / k.fy - 1), 0.01);
  EXPECT_LT(std::abs(r.k.cx / k.cx - 1), 0.01);
  EXPECT_LT(std::abs(r.k.cy / k.cy - 1), 0.01);
  EXPECT_LT(r.rms_px, 0.5);
}

}  // namespace
}  // namespace mbot::sim
