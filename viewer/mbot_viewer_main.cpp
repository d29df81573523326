// mbot_viewer: the live viewer in the browser (docs/viewer.md). Subscribes to every channel (or
// plays a log with --log FILE) and serves one web page on http://127.0.0.1:PORT/ that updates
// over a WebSocket: map, poses, particles, scan, path, frontiers, mission, pallets, camera, forks,
// channel rates, plots; a page can send goals, set the pose, switch SLAM mode, drive and move the
// forks (live only).
//   subscribes every channel; publishes PATH_REQUEST, SLAM_MODE, MBOT_MOTOR_COMMAND,
//              FORKLIFT_COMMAND when a page asks
//   settings   [viewer] of --config profiles (config/viewer/*.toml), flags override
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <random>
#include <thread>

#include "common/process_lcm.hpp"
#include "viewer/viewer_node_lcm.hpp"
#include "viewer/viewer_settings.hpp"

namespace {
int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
int64_t wall_ms() {  // the page compares its own clock (same computer) for the latency
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
std::string random_token() {
  std::random_device rd;
  std::string t;
  for (int i = 0; i < 4; ++i) t += fmt::format("{:08x}", rd());
  return t;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::viewer;
  ViewerOptions o;
  std::string log_file;
  auto options = [&](CLI::App& app, settings::Settings& s) {
    s.bind("viewer", viewer_fields(o));
    app.add_option("--log", log_file, "play this LCM log in the page instead of the live bus")
        ->check(CLI::ExistingFile);
  };
  return run_process(
      argc, argv, {"viewer", "MBot live viewer: a web page of the robot, live or from a log", ""},
      options, [&](const ProcessFlags& pf) {
        const ChannelNames name(pf.channel_overrides, viewer_channels());
        if (o.listen_all && o.token.empty()) o.token = random_token();
        ServerOptions so;
        so.bind = o.listen_all ? "0.0.0.0" : "127.0.0.1";
        so.port = o.port, so.token = o.token;
        so.root = o.web_root.empty() ? std::string(MBOT_SOURCE_DIR) + "/viewer/web" : o.web_root;
        WebServer server(so);
        ViewerNode node(o, name, server, log_file.empty() ? "live" : log_file);
        std::unique_ptr<LogPlayer> player;
        std::unique_ptr<Bus> bus;
        if (!log_file.empty()) {
          player = std::make_unique<LogPlayer>(log_file, node);
          node.on_playback = [&](const nlohmann::json& j) { return player->control(j); };
          spdlog::info("viewer: {} events of {} ({:.1f} s){}", player->events(), log_file,
                       player->state()["duration_s"].get<double>(),
                       player->end_problem().empty() ? "" : "; " + player->end_problem());
        } else {
          bus = std::make_unique<Bus>(pf.url);
          bus->subscribe_raw(".*", [&](const std::string& ch, const uint8_t* d, size_t n) {
            node.on_message(ch, {d, n}, now_us(), wall_ms());
          });
        }
        const std::string query = o.token.empty() ? "" : "?token=" + o.token;
        spdlog::info("viewer: open http://{}:{}/{} (pages: {})",
                     o.listen_all ? "THIS-COMPUTER" : "127.0.0.1", server.port(), query, so.root);
        if (o.listen_all)
          spdlog::warn("viewer: serving every network interface; token {}", o.token);
        const auto& stop_requested = install_stop_signals();
        int64_t last = now_us(), last_state = 0;
        while (!stop_requested) {
          if (bus) {
            bus->handle(10);
          } else {
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
            const int64_t t = now_us();
            player->step(static_cast<double>(t - last) * 1e-6);
            if (t - last_state > 250'000)
              server.publish("playback", player->state().dump()), last_state = t;
          }
          last = now_us();
          for (const auto& a : node.serve(last))
            if (bus) bus->publish_raw(a.channel, a.data);
        }
        spdlog::info("viewer: stopped; {} bad messages, {} bytes to pages, {} slow pages dropped",
                     node.bridge().bad_messages(), server.bytes_sent(), server.dropped_clients());
        return 0;
      });
}
