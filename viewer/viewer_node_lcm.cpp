// The viewer's node and log player (see viewer_node_lcm.hpp).
#include "viewer/viewer_node_lcm.hpp"

#include <fmt/format.h>

#include <cmath>

#include "common/lcm_types_lcm.hpp"

namespace mbot::viewer {

ViewerNode::ViewerNode(const ViewerOptions& o, const ChannelNames& names, WebServer& server,
                       std::string source)
    : o_(o),
      names_(names),
      server_(server),
      source_(std::move(source)),
      bridge_(std::make_unique<Bridge>(names, o)) {}

void ViewerNode::on_message(const std::string& channel, std::span<const uint8_t> data,
                            int64_t now_us, int64_t rx_ms) {
  auto s = bridge_->on_message(channel, data, now_us, rx_ms);
  for (auto& [key, text] : s.keyed) server_.publish(key, std::move(text));
  to_foxglove(channel, data);
  if (s.map) latest_map_ = std::move(s.map), latest_map_utime_ = s.map_utime, map_pending_ = true;
}

void ViewerNode::reset() {
  bridge_ = std::make_unique<Bridge>(names_, o_);
  map_ = MapChanges{};
  latest_map_.reset();
  map_pending_ = false;
  server_.send(-1, nlohmann::json{{"type", "reset"}}.dump());
}

void ViewerNode::to_foxglove(const std::string& channel, std::span<const uint8_t> data) {
  std::string type;
  const char* schema = nullptr;
  if (!lcm_json(data, type, schema, nullptr)) return;  // not one of our types: not advertised
  const auto [id, advertise] = foxglove_.channel(channel, "mbot_lcm_msgs." + type, schema);
  if (advertise) server_.send_foxglove(*advertise);
  if (!foxglove_.subscribed(id)) return;
  nlohmann::json j;
  if (!lcm_json(data, type, schema, &j)) return;
  const auto utime = lcm_utime_of(data);
  const uint64_t ns = utime && *utime > 0 ? static_cast<uint64_t>(*utime) * 1000u : 0u;
  const std::string payload = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  for (auto& f : foxglove_.frames(id, ns, payload))
    server_.publish_binary(f.client, "fox:" + std::to_string(f.subscription), std::move(f.bytes));
}

void ViewerNode::on_foxglove(const ServerEvent& e) {
  if (e.kind == ServerEvent::Kind::kOpen) {
    server_.send(e.client, foxglove_.server_info("mbot_viewer (" + source_ + ")"));
    if (const auto all = foxglove_.advertise_all(); !all.empty()) server_.send(e.client, all);
  } else if (e.kind == ServerEvent::Kind::kMessage) {
    if (const auto reply = foxglove_.on_client_text(e.client, e.text); !reply.empty())
      server_.send(e.client, reply);
  } else {
    foxglove_.on_client_closed(e.client);
  }
}

void ViewerNode::on_page(const ServerEvent& e, std::vector<Action>& out) {
  if (e.foxglove) return on_foxglove(e);
  if (e.kind == ServerEvent::Kind::kOpen) {
    nlohmann::json hello = {{"type", "hello"},
                            {"source", source_},
                            {"max_drive_v", o_.max_drive_v},
                            {"max_drive_w", o_.max_drive_w}};
    server_.send(e.client, hello.dump());
    if (const auto full = map_.full(latest_map_utime_); !full.is_null())
      server_.send(e.client, full.dump(), "map");
    return;
  }
  if (e.kind != ServerEvent::Kind::kMessage) return;
  const auto j = nlohmann::json::parse(e.text, nullptr, false);
  if (j.is_object() && j.value("op", "") == "playback") {
    nlohmann::json ack = {{"type", "ack"},
                          {"op", "playback"},
                          {"ok", false},
                          {"text", "live: there is no log to play"}};
    if (on_playback) ack = on_playback(j);
    server_.send(e.client, ack.dump());
    return;
  }
  auto a = bridge_->on_action(e.text);
  if (a.ack["ok"].get<bool>() && source_ != "live") {
    a.ack = {{"type", "ack"},
             {"op", a.ack["op"]},
             {"ok", false},
             {"text", "playing a log: nothing is sent to a robot"}};
    a.channel.clear(), a.data.clear();
  }
  server_.send(e.client, a.ack.dump());
  if (!a.channel.empty()) out.push_back(std::move(a));
}

std::vector<Action> ViewerNode::serve(int64_t now_us) {
  std::vector<Action> out;
  for (const auto& e : server_.poll()) on_page(e, out);
  if (map_pending_ && (now_us - last_map_us_ >= static_cast<int64_t>(o_.map_period_s * 1e6) ||
                       now_us < last_map_us_)) {
    map_pending_ = false, last_map_us_ = now_us;
    if (const auto m = map_.update(*latest_map_, latest_map_utime_); !m.is_null()) {
      server_.send(-1, m.dump(), "map");
      ++map_messages_;
    }
  }
  if (now_us - last_channels_us_ >= static_cast<int64_t>(o_.channels_period_s * 1e6) ||
      now_us < last_channels_us_) {
    last_channels_us_ = now_us;
    server_.publish("channels", nlohmann::json{{"type", "channels"},
                                               {"list", bridge_->monitor().snapshot(now_us)},
                                               {"bad_messages", bridge_->bad_messages()},
                                               {"sent_bytes", server_.bytes_by_kind()},
                                               {"map_messages", map_messages_},
                                               {"whole_map_bytes", map_.whole_bytes()},
                                               {"pages", server_.clients()}}
                                    .dump());
  }
  return out;
}

namespace {
std::vector<LogEvent> read_log(const std::string& path, std::string& end_problem) {
  LogReader r(path);
  std::vector<LogEvent> out;
  uint64_t bytes = 0;
  while (auto e = r.next()) {
    bytes += e->data.size() + e->channel.size();
    if (bytes > LogPlayer::kMaxBytes)
      throw std::runtime_error(path +
                               ": more than 2 GB of messages; the viewer plays smaller logs");
    if (!out.empty() && e->timestamp < out.back().timestamp) e->timestamp = out.back().timestamp;
    out.push_back(std::move(*e));
  }
  end_problem = r.end_problem();
  if (out.empty())
    throw std::runtime_error(path + ": no events" +
                             (end_problem.empty() ? "" : " (" + end_problem + ")"));
  return out;
}
}  // namespace

LogPlayer::LogPlayer(const std::string& path, ViewerNode& node)
    : node_(node),
      events_(read_log(path, end_problem_)),
      clock_(events_.front().timestamp, events_.back().timestamp) {}

void LogPlayer::deliver_to(int64_t t_us) {
  for (; next_ < events_.size() && events_[next_].timestamp <= t_us; ++next_) {
    const auto& e = events_[next_];
    node_.on_message(e.channel, e.data, e.timestamp);
  }
}

void LogPlayer::step(double wall_s) { deliver_to(clock_.advance(wall_s)); }

nlohmann::json LogPlayer::control(const nlohmann::json& j) {
  nlohmann::json ack = {{"type", "ack"}, {"op", "playback"}, {"ok", true}};
  const std::string action = j.value("action", "");
  if (action == "play") {
    const int64_t before = clock_.position();
    clock_.play();
    if (clock_.position() < before) node_.reset(), next_ = 0;
  } else if (action == "pause") {
    clock_.pause();
  } else if (action == "seek" && j.contains("t_s") && j["t_s"].is_number()) {
    const double t = j["t_s"].get<double>();
    if (!std::isfinite(t))
      return {{"type", "ack"}, {"op", "playback"}, {"ok", false}, {"text", "t_s"}};
    if (clock_.seek(events_.front().timestamp + static_cast<int64_t>(t * 1e6)))
      node_.reset(), next_ = 0;
    deliver_to(clock_.position());
  } else if (action == "speed" && j.contains("speed") && j["speed"].is_number()) {
    clock_.set_speed(j["speed"].get<double>());
  } else {
    return {{"type", "ack"},
            {"op", "playback"},
            {"ok", false},
            {"text", "playback needs action play, pause, seek (t_s) or speed (speed)"}};
  }
  ack["text"] = fmt::format(
      "{} at {:g}x, {:.1f} of {:.1f} s", clock_.playing() ? "playing" : "paused", clock_.speed(),
      clock_.state()["t_s"].get<double>(), clock_.state()["duration_s"].get<double>());
  ack["state"] = clock_.state();
  return ack;
}

}  // namespace mbot::viewer
