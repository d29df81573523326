// pallet_detector: pallets from their AprilTags.
//   subscribes CAMERA_IMAGE (image_t, 8-bit gray), SLAM_POSE (the map pose at each image's time)
//              MBOT_TIMESYNC (with --device: the host's clock for the frames' stamps)
//   publishes  MBOT_APRILTAG_ARRAY (the course's type: tag poses in the camera frame) and
//              PALLET_DETECTIONS (pallet poses in the robot and map frames, every frame)
//   lockstep   with --lockstep NAME it acknowledges each MBOT_ENCODERS (its frames are done)
//   device     --device N|PATH reads a camera (OpenCV VideoCapture) instead of CAMERA_IMAGE; its
//              frames stamped on the host's clock (MBOT_TIMESYNC, as the lidar's scans and so
//              SLAM_POSE are); a camera missing or gone (unplugged) is opened again every 0.5 s
//   settings   [detector] and [camera] of --config profiles (config/detector, config/camera);
//              --calibration YAML (./mbot calibrate camera) overrides the camera's intrinsics
#include <spdlog/spdlog.h>

#include <chrono>
#include <deque>
#include <functional>
#include <optional>
#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>

#include "common/messages_lcm.hpp"
#include "common/host_clock_lcm.hpp"
#include "common/process_lcm.hpp"
#include "common/trajectory.hpp"
#include "forklift/camera_device.hpp"
#include "forklift/forklift_lcm.hpp"

namespace {

using namespace mbot;
using namespace mbot::forklift;

// Frames from the camera device until stopped, each stamped on the host's clock (before its
// first timesync: the time since the start). A camera that cannot be opened, or that stops
// delivering (unplugged), is said once and opened again every 0.5 s: never an exit.
void read_camera(const std::string& device, Bus& bus, const HostClock& host,
                 const std::atomic<bool>& stop,
                 const std::function<void(const GrayImage&, int64_t)>& on_frame) {
  using Clock = std::chrono::steady_clock;
  constexpr auto kRetry = std::chrono::milliseconds(500);
  const auto t0 = Clock::now();
  auto stamp = [&] {
    return host.now_us().value_or(
        std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count());
  };
  auto wait = [&] {  // the bus served meanwhile
    const auto until = Clock::now() + kRetry;
    while (!stop && Clock::now() < until) bus.handle(50);
  };
  std::optional<CameraDevice> cam;
  bool told = false;  // the camera's absence said (once until it is back)
  while (!stop) {
    if (!cam) {
      try {
        cam.emplace(device);
        spdlog::info("pallet_detector: camera {} open", device);
        told = false;
      } catch (const std::runtime_error& e) {
        if (!told) spdlog::warn("pallet_detector: {}; trying again every 0.5 s", e.what());
        told = true;
        wait();
        continue;
      }
    }
    const GrayImage* g = nullptr;
    try {
      g = &cam->read();
    } catch (const std::runtime_error& e) {
      spdlog::warn("pallet_detector: {} (unplugged?); opening it again", e.what());
      cam.reset();
      told = true;
      wait();
      continue;
    }
    while (bus.raw().handleTimeout(0) > 0) {  // what arrived, without blocking
    }
    on_frame(*g, stamp());
  }
}

}  // namespace

int main(int argc, char** argv) {
  PalletDetectorOptions opt;
  CameraModel camera;
  std::string calibration, device;
  auto options = [&](CLI::App& app, settings::Settings& s) {
    s.bind("detector", pallet_detector_fields(opt));
    s.bind("camera", camera_fields(camera));
    app.add_option("--calibration", calibration, "camera YAML (intrinsics, distortion)");
    app.add_option("--device", device, "read this camera (index or path) instead of CAMERA_IMAGE");
  };
  return run_process(
      argc, argv, {"pallet_detector", "AprilTag pallet detector"}, options,
      [&](const ProcessFlags& pf) {
        const ChannelNames name(pf.channel_overrides,
                                {"CAMERA_IMAGE", "MBOT_APRILTAG_ARRAY", "MBOT_ENCODERS",
                                 "MBOT_TIMESYNC", "PALLET_DETECTIONS", "SIM_ACK", "SLAM_POSE"});
        const Intrinsics k =
            calibration.empty() ? camera.intrinsics() : load_intrinsics(calibration);
        PalletDetector det(opt, default_pallet_table(opt.pallets), camera, k);
        PalletTracker tracker(opt.gate_m);
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        std::vector<TimedPose> poses;
        int frames = 0, seen = 0;
        auto handle = [&](const uint8_t* data, int w, int h, int stride, int64_t utime) {
          if ((k.width && w != k.width) || (k.height && h != k.height)) {
            throw MessageError(fmt::format("CAMERA_IMAGE: {}x{} but the camera is {}x{}", w, h,
                                           k.width, k.height));
          }
          const FrameResult r = det.process(data, w, h, stride);
          Pose2 robot;
          const bool localized = pose_at(poses, utime, robot, 200'000);
          std::vector<const TrackedPallet*> tracks;
          for (const auto& o : r.pallets)
            tracks.push_back(localized ? &tracker.update(o, robot, utime) : nullptr);
          bus.publish(name("MBOT_APRILTAG_ARRAY"), to_lcm(r.tags, utime));
          bus.publish(name("PALLET_DETECTIONS"), to_lcm(r, tracks, utime));
          ++frames;
          seen += r.pallets.empty() ? 0 : 1;
        };
        bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("SLAM_POSE"), [&](const auto& m) {
          poses.push_back(from_lcm(m));
          if (poses.size() > 2000) poses.erase(poses.begin(), poses.begin() + 1000);
        });
        bus.subscribe<mbot_lcm_msgs::image_t>(name("CAMERA_IMAGE"), [&](const auto& m) {
          const GrayView v = from_lcm(m);
          handle(v.data, v.width, v.height, v.stride, m.utime);
        });
        // In lockstep a tick's image comes before its MBOT_ENCODERS (the simulator's last
        // message of a tick): acknowledging those, every frame is processed before the next tick.
        bus.subscribe<mbot_lcm_msgs::mbot_encoder_t>(name("MBOT_ENCODERS"), [&](const auto& m) {
          publish_ack(bus, name("SIM_ACK"), m.utime, pf.lockstep);
        });
        spdlog::info("pallet_detector: {} pallets, family {}, decimate {}, {}", opt.pallets,
                     opt.tags.family, opt.tags.decimate,
                     device.empty() ? "images from " + name("CAMERA_IMAGE") : "camera " + device);
        if (device.empty()) {
          while (!stop_requested) bus.handle(100);
        } else {
          const HostClock host(bus, name("MBOT_TIMESYNC"), false);
          read_camera(device, bus, host, stop_requested, [&](const GrayImage& g, int64_t utime) {
            handle(g.pixels.data(), g.width, g.height, g.width, utime);
          });
        }
        spdlog::info("pallet_detector: {} frames, {} with a pallet, {} bad messages", frames, seen,
                     bus.bad_messages());
        return 0;
      });
}
