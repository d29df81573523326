#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "forklift/tag_detector.hpp"

namespace mbot::forklift {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string refusal(const std::string& text) {
  try {
    load_intrinsics(write("camera_refused.yaml", text));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CameraYaml, ReadsWhatSaveIntrinsicsWrites) {
  Intrinsics k;
  k.fx = 612.5, k.fy = 611.25, k.cx = 319.75, k.cy = 241.5, k.width = 640, k.height = 480;
  k.distortion = {0.1, -0.25, 0.001, -0.002, 0.05};
  const std::string path = ::testing::TempDir() + "camera_roundtrip.yaml";
  save_intrinsics(path, k, 0.31, 12);
  const Intrinsics r = load_intrinsics(path);
  EXPECT_EQ(r.fx, k.fx);
  EXPECT_EQ(r.fy, k.fy);
  EXPECT_EQ(r.cx, k.cx);
  EXPECT_EQ(r.cy, k.cy);
  EXPECT_EQ(r.width, 640);
  EXPECT_EQ(r.height, 480);
  EXPECT_EQ(r.distortion, k.distortion);
}

TEST(CameraYaml, ReadsRosCameraCalibrationFiles) {
  const Intrinsics r = load_intrinsics(write("camera_ros.yaml", R"(image_width: 1280
image_height: 720
camera_name: mbot_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [900.1, 0, 640.2, 0, 901.3, 360.4, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.3, 0.1, 0, 0, 0]
)"));
  EXPECT_DOUBLE_EQ(r.fx, 900.1);
  EXPECT_DOUBLE_EQ(r.fy, 901.3);
  EXPECT_DOUBLE_EQ(r.cx, 640.2);
  EXPECT_DOUBLE_EQ(r.cy, 360.4);
  EXPECT_EQ(r.width, 1280);
  ASSERT_EQ(r.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(r.distortion[0], -0.3);
}

TEST(CameraYaml, RefusesBadFilesNamingWhatIsWrong) {
  const std::string K =
      "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n";
  EXPECT_EQ(refusal(K), "(accepted)") << "a plain camera_matrix is a calibration";
  EXPECT_NE(refusal("").find("not a map of keys"), std::string::npos);
  EXPECT_NE(refusal("[1, 2").find("not a camera calibration YAML"), std::string::npos);
  EXPECT_NE(refusal("image_width: 640\n").find("camera_matrix missing"), std::string::npos);
  EXPECT_NE(refusal("camera_matrix:\n  rows: 3\n  cols: 1000000000\n  data: [1]\n")
                .find("not a 3x3 matrix"),
            std::string::npos);
  EXPECT_NE(refusal("camera_matrix:\n  rows: 3\n  cols: 3\n  data: [600, 0, 320, 0, .nan, 240, 0, "
                    "0, 1]\n")
                .find("not a finite number"),
            std::string::npos);
  EXPECT_NE(refusal("camera_matrix:\n  rows: 3\n  cols: 3\n  data: [-600, 0, 320, 0, 600, 240, 0, "
                    "0, 1]\n")
                .find("fx or fy <= 0"),
            std::string::npos);
  EXPECT_NE(refusal(K + "image_width: 1e9\n").find("image_width"), std::string::npos);
  EXPECT_NE(refusal(K + "distortion_coefficients: {rows: 1, cols: 20, data: [0]}\n")
                .find("at most 14 values"),
            std::string::npos);
  EXPECT_THROW(load_intrinsics("/nonexistent/camera.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace mbot::forklift
