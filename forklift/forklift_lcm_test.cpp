#include "forklift/forklift_lcm.hpp"

#include <gtest/gtest.h>

#include "common/bus_lcm.hpp"

namespace mbot::forklift {
namespace {

mbot_lcm_msgs::image_t image(int w, int h) {
  return to_lcm_image(std::vector<uint8_t>(static_cast<size_t>(w * h), 7), w, h, 5, 8000);
}

TEST(ForkliftLcm, ImagesAreCheckedBeforeUse) {
  const auto ok = image(64, 48);
  const GrayView v = from_lcm(ok);
  EXPECT_EQ(v.width, 64);
  EXPECT_EQ(v.stride, 64);
  EXPECT_EQ(v.data[0], 7);
  auto bad = ok;
  bad.pixel_format = 3;  // e.g. an RGB image
  EXPECT_THROW(from_lcm(bad), MessageError);
  bad = ok;
  bad.height = 49;  // data of the wrong size
  EXPECT_THROW(from_lcm(bad), MessageError);
  bad = ok;
  bad.row_stride = 10;
  EXPECT_THROW(from_lcm(bad), MessageError);
  bad = ok;
  bad.width = 1 << 20;  // a size claim no camera has: refused before anything is touched
  EXPECT_THROW(from_lcm(bad), MessageError);
  bad = ok;
  bad.size = 5;
  EXPECT_THROW(from_lcm(bad), MessageError);
}

TEST(ForkliftLcm, CommandsAndStatus) {
  mbot_lcm_msgs::forklift_command_t m{};
  m.name = "";
  m.height_mm = NAN;
  EXPECT_THROW(from_lcm(m), MessageError);
  m.name = "stack";
  const ForkliftCommand c = from_lcm(m);
  EXPECT_EQ(c.name, "stack");
  ForkliftStatus st;
  st.fault = true;
  st.error = "servo 2: no reply";
  st.servos = {{1, true, 10.0, 0.1, 40, 7.4, false, 0}, {2, false, 9.0, 0.1, 45, 7.3, false, 1}};
  const auto s = to_lcm(st, 9);
  EXPECT_TRUE(s.fault);
  EXPECT_EQ(s.error, "servo 2: no reply");
  EXPECT_EQ(s.servo_errors, 1);
  EXPECT_NEAR(s.voltage, 7.4, 1e-6);
}

TEST(ForkliftLcm, AprilTagArrayIsTheCoursesLayout) {
  TagDetection t;
  t.id = 30;
  TagPose p;
  p.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  p.t = Eigen::Vector3d(0.1, -0.05, 0.8);
  t.pose = p;
  const auto a = to_lcm(std::vector<TagDetection>{t, TagDetection{}}, 42);
  ASSERT_EQ(a.array_size, 1);  // a detection without a pose is left out
  EXPECT_EQ(a.detections[0].tag_id, 30);
  EXPECT_NEAR(a.detections[0].pose.z, 0.8, 1e-6);
  // [qx, qy, qz, qw] of a rotation about y.
  EXPECT_NEAR(a.detections[0].pose.angles_quat[1], std::sin(0.15), 1e-6);
  EXPECT_NEAR(a.detections[0].pose.angles_quat[3], std::cos(0.15), 1e-6);
}

TEST(ForkliftLcm, StatusAndDetectionsReadBackAsTheyWereSent) {
  ForkliftStatus st;
  st.height_mm = 29.5, st.target_mm = 30, st.moving = true, st.lifted_n = 1.4;
  const ForkliftStatus back = from_lcm(to_lcm(st, 5));
  EXPECT_NEAR(back.height_mm, 29.5, 1e-5);
  EXPECT_TRUE(back.moving);
  EXPECT_NEAR(back.lifted_n, 1.4, 1e-5);
  auto bad = to_lcm(st, 5);
  bad.height_mm = std::nanf("");
  EXPECT_THROW(from_lcm(bad), MessageError);

  FrameResult r;
  PalletObservation o;
  o.pallet_id = 2, o.in_robot = {2.4, 0.1, 3.1}, o.range_m = 2.4, o.tag_ids = {70, 7};
  r.pallets.push_back(o);
  const auto m = to_lcm(r, {nullptr}, 77);
  const FrameResult f = from_lcm(m);
  ASSERT_EQ(f.pallets.size(), 1u);
  EXPECT_EQ(f.pallets[0].pallet_id, 2);
  EXPECT_NEAR(f.pallets[0].in_robot.x, 2.4, 1e-5);
  EXPECT_NEAR(f.pallets[0].in_robot.theta, 3.1, 1e-5);
  ASSERT_EQ(f.tags.size(), 2u);  // the tags by ID: the mission checks which face sizes were seen
  EXPECT_EQ(f.tags[0].id, 70);
  EXPECT_EQ(m.num_tags, 0);  // no tag detections in r: none carried
  TagDetection t;
  t.id = 70, t.decision_margin = 55;
  t.corners = {Eigen::Vector2d(10, 20), Eigen::Vector2d(30, 20), Eigen::Vector2d(30, 40),
               Eigen::Vector2d(10, 40)};
  r.tags.push_back(t);
  const auto with_tags = to_lcm(r, {nullptr}, 78);
  ASSERT_EQ(with_tags.num_tags, 1);  // the tags used, with their corners in the image
  EXPECT_EQ(with_tags.tags[0].id, 70);
  EXPECT_FLOAT_EQ(with_tags.tags[0].corners_px[2], 30.0f);
  EXPECT_FLOAT_EQ(with_tags.tags[0].corners_px[7], 40.0f);
  EXPECT_FLOAT_EQ(with_tags.tags[0].margin, 55.0f);
  auto lying = m;
  lying.num = 5;  // claims more than it carries
  EXPECT_THROW(from_lcm(lying), MessageError);
  auto nan = m;
  nan.detections[0].x_robot = std::nanf("");
  EXPECT_THROW(from_lcm(nan), MessageError);
}

}  // namespace
}  // namespace mbot::forklift
