// detect_tags (./mbot detect-tags): AprilTags in image files, with their poses.
//   ./mbot detect-tags IMAGE... --family F --tag-size M --intrinsics fx,fy,cx,cy [--json F]
// Per image and tag: id, corners (px, the library's order), pose (R, t: tag -> camera, m),
// reprojection error (px) and decision margin. An image that cannot be read is reported and
// skipped; the exit code is then 1.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "forklift/tag_detector.hpp"

namespace {
// One tag as JSON, and its line on stdout.
nlohmann::json report_tag(const mbot::forklift::TagDetection& t) {
  nlohmann::json jt{{"id", t.id}, {"hamming", t.hamming}, {"decision_margin", t.decision_margin}};
  jt["corners"] = nlohmann::json::array();
  for (const auto& c : t.corners) jt["corners"].push_back({c.x(), c.y()});
  std::string pose_text;
  if (t.pose) {
    nlohmann::json R = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) R.push_back({t.pose->R(r, 0), t.pose->R(r, 1), t.pose->R(r, 2)});
    jt["R"] = R;
    jt["t"] = {t.pose->t.x(), t.pose->t.y(), t.pose->t.z()};
    jt["reprojection_px"] = t.pose->reprojection_px;
    jt["ambiguous"] = t.ambiguous;
    pose_text = fmt::format("  t = ({:.4f}, {:.4f}, {:.4f}) m, reprojection {:.3f} px{}",
                            t.pose->t.x(), t.pose->t.y(), t.pose->t.z(), t.pose->reprojection_px,
                            t.ambiguous ? " (ambiguous)" : "");
  } else {
    jt["R"] = nullptr;
    jt["t"] = nullptr;
    jt["reprojection_px"] = nullptr;
  }
  std::cout << fmt::format(
      "  id {:4d}  margin {:6.1f}  corners ({:.1f},{:.1f}) ({:.1f},{:.1f}) ({:.1f},{:.1f}) "
      "({:.1f},{:.1f}){}\n",
      t.id, t.decision_margin, t.corners[0].x(), t.corners[0].y(), t.corners[1].x(),
      t.corners[1].y(), t.corners[2].x(), t.corners[2].y(), t.corners[3].x(), t.corners[3].y(),
      pose_text);
  return jt;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace mbot::forklift;
  CLI::App app{"AprilTag detection and tag poses in image files"};
  std::vector<std::string> images;
  DetectorOptions o;
  o.decimate = 1.0;
  o.min_margin = 0.0;
  double tag_size = 0.0;
  std::string intrinsics, calibration, json_path;
  bool no_refine = false;
  app.add_option("images", images, "image files (PNG, JPEG, PGM, ...)")->required();
  app.add_option("--family", o.family, "tag family")->capture_default_str();
  app.add_option("--tag-size", tag_size, "tag side in metres (black border); 0 = no pose")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--intrinsics", intrinsics, "fx,fy,cx,cy in pixels");
  app.add_option("--calibration", calibration,
                 "camera YAML (./mbot calibrate camera) instead of --intrinsics");
  app.add_option("--decimate", o.decimate, "quad decimation")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 16.0));
  app.add_option("--threads", o.threads, "detector threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--sigma", o.sigma, "Gaussian blur sigma")->capture_default_str();
  app.add_option("--sharpening", o.sharpening, "decode sharpening")->capture_default_str();
  app.add_option("--min-margin", o.min_margin, "reject below this decision margin")
      ->capture_default_str();
  app.add_option("--max-hamming", o.max_hamming, "bit errors corrected at most")
      ->capture_default_str()
      ->check(CLI::Range(0, 3));
  app.add_option("--ids", o.expected_ids, "accept only these IDs");
  app.add_flag("--no-refine-edges", no_refine, "do not refine the quad edges");
  app.add_option("--json", json_path, "write the detections as JSON");
  CLI11_PARSE(app, argc, argv);
  o.refine_edges = !no_refine;
  try {
    Intrinsics k;
    if (!calibration.empty()) k = load_intrinsics(calibration);
    if (!intrinsics.empty()) k = parse_intrinsics(intrinsics);
    if (tag_size > 0 && !k.valid())
      throw std::invalid_argument("a pose needs --intrinsics or --calibration");
    TagDetector det(o);
    nlohmann::json out;
    out["images"] = nlohmann::json::array();
    int failed = 0;
    for (const auto& file : images) {
      GrayImage im;
      try {
        im = load_gray(file);
      } catch (const std::exception& e) {
        std::cerr << fmt::format("detect-tags: {}; skipped\n", e.what());
        ++failed;
        continue;
      }
      auto tags = det.detect(im.pixels.data(), im.width, im.height, im.width);
      estimate_poses(tags, k, [&](int) { return tag_size; });
      nlohmann::json ji{{"file", file},
                        {"width", im.width},
                        {"height", im.height},
                        {"tags", nlohmann::json::array()}};
      std::cout << fmt::format("{}: {} tag(s)\n", file, tags.size());
      for (const auto& t : tags) ji["tags"].push_back(report_tag(t));
      out["images"].push_back(ji);
    }
    if (!json_path.empty()) {
      std::ofstream f(json_path);
      if (!f) throw std::runtime_error(json_path + ": cannot write");
      f << out.dump(2) << "\n";
    }
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "detect-tags: " << e.what() << "\n";
    return 2;
  }
}
