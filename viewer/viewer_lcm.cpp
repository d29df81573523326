#include "viewer/viewer_lcm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <mbot_lcm_msgs/all_types.hpp>
#include <mbot_lcm_msgs/exploration_info_t.hpp>
#include <mbot_lcm_msgs/exploration_status_t.hpp>
#include <mbot_lcm_msgs/json.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/mission_command_t.hpp>
#include <mbot_lcm_msgs/mission_status_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/pallets_t.hpp>
#include <mbot_lcm_msgs/planner_status_t.hpp>
#include <mbot_lcm_msgs/sim_collision_t.hpp>

#include "common/lcm_types_lcm.hpp"
#include "common/message_seal.hpp"
#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "forklift/forklift_lcm.hpp"
#include "slam/slam_lcm.hpp"

namespace mbot::viewer {

const std::initializer_list<const char*>& viewer_channels() {
  static const std::initializer_list<const char*> k = {
      "CAMERA_IMAGE",       "CONTROLLER_PATH",  "CONTROLLER_TARGET", "EXPLORATION_INFO",
      "EXPLORATION_STATUS", "FORKLIFT_COMMAND", "FORKLIFT_STATUS",   "LIDAR",
      "MBOT_MOTOR_COMMAND", "MISSION_COMMAND",  "MISSION_STATUS",    "ODOMETRY",
      "PALLET_DETECTIONS",  "PATH_REQUEST",     "PLANNER_STATUS",    "SIM_COLLISION",
      "SLAM_MAP",           "SLAM_MODE",        "SLAM_PARTICLES",    "SLAM_POSE",
      "SLAM_STATUS",        "TRUE_PALLETS",     "TRUE_POSE"};
  return k;
}

namespace {
template <class... T>
struct JsonOf {
  template <class U>
  static bool one(std::span<const uint8_t> d, std::string& type, const char*& schema,
                  nlohmann::json* json) {
    if (json) {
      U m{};
      const int n = m.decode(d.data(), 0, static_cast<int>(d.size()));
      if (n < 0 || check_seal(d, static_cast<size_t>(n)) == SealCheck::kBroken) return false;
      *json = mbot_lcm_msgs::to_json(m);
    }
    type = U::getTypeName(), schema = mbot_lcm_msgs::json_schema<U>();
    return true;
  }
  static bool of(uint64_t hash, std::span<const uint8_t> d, std::string& type, const char*& schema,
                 nlohmann::json* json) {
    bool done = false;  // the first type with the fingerprint (odometry_t = pose_xyt_t: one)
    ((!done && static_cast<uint64_t>(T::getHash()) == hash &&
      (done = one<T>(d, type, schema, json))),
     ...);
    return done;
  }
};
}  // namespace

bool lcm_json(std::span<const uint8_t> data, std::string& type, const char*& schema,
              nlohmann::json* json) {
  if (data.size() < 8) return false;
  uint64_t hash = 0;
  for (int i = 0; i < 8; ++i) hash = (hash << 8) | data[static_cast<size_t>(i)];
  return mbot_lcm_msgs::WithEveryType<JsonOf>::of(hash, data, type, schema, json);
}

namespace {
template <class T>
T decoded(std::span<const uint8_t> data) {
  T m{};
  if (m.decode(data.data(), 0, static_cast<int>(data.size())) < 0)
    throw MessageError("does not decode as " + std::string(T::getTypeName()));
  return m;
}
/// A float for JSON: rounded to 4 decimals (what a page can show), non-finite refused.
double num(double v) {
  if (!std::isfinite(v)) throw MessageError("a non-finite value");
  return std::round(v * 1e4) / 1e4;
}
nlohmann::json pose_json(const std::string& channel, const TimedPose& p) {
  return {{"type", "pose"},     {"channel", channel}, {"utime", p.utime},
          {"x", num(p.pose.x)}, {"y", num(p.pose.y)}, {"theta", num(p.pose.theta)}};
}
template <class V>
void check_size(const V& v, int32_t n, const char* what) {
  if (n < 0 || static_cast<size_t>(n) != v.size())
    throw MessageError(std::string(what) + " does not match its count");
}
const char* exploration_state_name(int s) {
  using E = mbot_lcm_msgs::exploration_status_t;
  switch (s) {
    case E::STATE_INITIALIZING:
      return "initializing";
    case E::STATE_EXPLORING_MAP:
      return "exploring";
    case E::STATE_RETURNING_HOME:
      return "returning home";
    case E::STATE_COMPLETED_EXPLORATION:
      return "completed";
    case E::STATE_FAILED_EXPLORATION:
      return "failed";
    default:
      return "unknown";
  }
}
nlohmann::json particles_json(const mbot_lcm_msgs::particles_t& m) {
  check_size(m.particles, m.num_particles, "particles");
  std::vector<float> xyt;
  xyt.reserve(m.particles.size() * 3);
  for (const auto& p : m.particles) {
    if (!std::isfinite(p.pose.x) || !std::isfinite(p.pose.y) || !std::isfinite(p.pose.theta))
      throw MessageError("a non-finite particle");
    xyt.insert(xyt.end(), {p.pose.x, p.pose.y, p.pose.theta});
  }
  return {{"type", "particles"},
          {"utime", m.utime},
          {"n", m.particles.size()},
          {"xyt", base64(reinterpret_cast<const uint8_t*>(xyt.data()), xyt.size() * 4)}};
}
nlohmann::json scan_json(const LaserScan& s) {
  auto r = nlohmann::json::array(), t = nlohmann::json::array();
  for (size_t i = 0; i < s.ranges.size(); ++i) {
    if (!std::isfinite(s.ranges[i]) || !std::isfinite(s.thetas[i])) continue;  // a NaN beam
    r.push_back(std::round(s.ranges[i] * 1000.0) / 1000.0);
    t.push_back(std::round(s.thetas[i] * 1e4) / 1e4);
  }
  return {{"type", "scan"}, {"utime", s.utime}, {"ranges", r}, {"thetas", t}, {"angle_sign", -1}};
}
nlohmann::json mission_json(const mbot_lcm_msgs::mission_status_t& m) {
  check_size(m.pallets, m.num_pallets, "pallets");
  check_size(m.plan, m.num_plan, "plan");
  auto pallets = nlohmann::json::array(), plan = nlohmann::json::array();
  for (const auto& p : m.pallets)
    pallets.push_back({{"id", p.id},
                       {"x", num(p.x)},
                       {"y", num(p.y)},
                       {"theta", num(p.theta)},
                       {"seen", p.seen},
                       {"delivered", p.delivered}});
  for (const auto& p : m.plan) plan.push_back({num(p.x), num(p.y)});
  check_size(m.zones, m.num_zones, "zones");
  auto zones = nlohmann::json::array();
  for (const auto& z : m.zones)
    zones.push_back({{"name", z.name},
                     {"cx", num(z.cx)},
                     {"cy", num(z.cy)},
                     {"width", num(z.width)},
                     {"height", num(z.height)}});
  return {{"type", "mission"},
          {"utime", m.utime},
          {"task", m.task},
          {"task_kind", m.task_kind},
          {"state", m.state},
          {"pick_state", m.pick_state},
          {"message", m.message},
          {"failure", m.failure},
          {"waypoints_reached", m.waypoints_reached},
          {"delivered", m.delivered},
          {"pallets", pallets},
          {"plan", plan},
          {"paused", m.paused != 0},
          {"zones", zones}};
}
nlohmann::json exploration_info_json(const mbot_lcm_msgs::exploration_info_t& m) {
  check_size(m.frontier_x, m.num_frontiers, "frontier_x");
  check_size(m.frontier_y, m.num_frontiers, "frontier_y");
  auto f = nlohmann::json::array();
  for (size_t i = 0; i < m.frontier_x.size(); ++i)
    f.push_back({num(m.frontier_x[i]), num(m.frontier_y[i])});
  return {{"type", "exploration_info"},
          {"utime", m.utime},
          {"state", exploration_state_name(m.state)},
          {"frontiers", f},
          {"target", {num(m.target_x), num(m.target_y)}},
          {"message", m.message}};
}
/// The simulator's pallets, drawn in the SLAM frame.
nlohmann::json true_pallets_json(const mbot_lcm_msgs::pallets_t& m, const TruthFrame& frame) {
  check_size(m.pallets, m.num, "pallets");
  auto pallets = nlohmann::json::array();
  for (const auto& p : m.pallets) {
    const Pose2 q = frame.to_slam({p.x, p.y, p.theta});
    pallets.push_back({{"id", p.id},
                       {"x", num(q.x)},
                       {"y", num(q.y)},
                       {"theta", num(q.theta)},
                       {"z", num(p.z)},
                       {"on", p.on}});
  }
  return {{"type", "true_pallets"}, {"utime", m.utime}, {"pallets", pallets},
          {"pushes", m.pushes},     {"drops", m.drops}, {"fork_height_mm", num(m.fork_height_mm)}};
}
nlohmann::json detections_json(const mbot_lcm_msgs::pallet_detections_t& m) {
  check_size(m.detections, m.num, "detections");
  auto d = nlohmann::json::array();
  for (const auto& p : m.detections) {
    nlohmann::json j = {{"id", p.pallet_id},
                        {"range_m", num(p.range_m)},
                        {"reliable", p.reliable},
                        {"face", p.face},
                        {"in_map", p.in_map}};
    if (p.in_map) j["map"] = {num(p.x_map), num(p.y_map), num(p.theta_map)};
    d.push_back(j);
  }
  check_size(m.tags, m.num_tags, "tags");
  auto tags = nlohmann::json::array();
  for (const auto& t : m.tags) {
    auto c = nlohmann::json::array();
    for (float v : t.corners_px) c.push_back(num(v));
    tags.push_back({{"id", t.id}, {"corners", c}});
  }
  return {{"type", "detections"},
          {"utime", m.utime},
          {"detections", d},
          {"rejected", m.rejected},
          {"tags", tags}};
}
/// The camera frame halved (a 2 x 2 mean) as base64 gray bytes.
nlohmann::json image_json(const mbot_lcm_msgs::image_t& m) {
  const auto v = forklift::from_lcm(m);
  const int w = v.width / 2, h = v.height / 2;
  std::vector<uint8_t> half(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint8_t* p = v.data + static_cast<size_t>(2 * y) * v.stride + 2 * x;
      half[static_cast<size_t>(y) * w + x] =
          static_cast<uint8_t>((p[0] + p[1] + p[v.stride] + p[v.stride + 1] + 2) / 4);
    }
  return {{"type", "image"},
          {"utime", m.utime},
          {"width", w},
          {"height", h},
          {"gray", base64(half.data(), half.size())}};
}
}  // namespace

void Bridge::shown(Shown& out, const std::string& key, nlohmann::json j) const {
  if (rx_ms_ > 0) j["rx_ms"] = rx_ms_;
  out.keyed.emplace_back(key, j.dump());
}

Shown Bridge::on_message(const std::string& channel, std::span<const uint8_t> data, int64_t now_us,
                         int64_t rx_ms) {
  Shown out;
  rx_ms_ = rx_ms;
  monitor_.on_message(channel, lcm_type_of(data), data.size(), now_us);
  try {
    decode(channel, data, out);
  } catch (const std::logic_error&) {  // a bug (a channel name missing from the list): not hidden
    throw;
  } catch (const std::exception&) {  // MessageError, MapError: counted, not shown
    ++bad_;
    out = {};
  }
  return out;
}

void Bridge::decode(const std::string& channel, std::span<const uint8_t> data, Shown& out) {
  if (channel == name_("SLAM_POSE")) {
    const auto p = from_lcm(decoded<mbot_lcm_msgs::pose_xyt_t>(data));
    bus_utime_ = std::max(bus_utime_, p.utime);
    auto j = pose_json("SLAM_POSE", p);
    const auto t = truth_.at(p.utime);
    frame_.on_slam_pose(p.pose, t);
    slam_pose_ = p.pose;
    if (t && frame_.measured()) j["error_m"] = num(distance(p.pose, frame_.to_slam(*t)));
    shown(out, "pose:SLAM_POSE", j);
  } else if (channel == name_("TRUE_POSE")) {
    auto p = from_lcm(decoded<mbot_lcm_msgs::pose_xyt_t>(data));
    bus_utime_ = std::max(bus_utime_, p.utime);
    truth_.add(p);
    if (!frame_.known()) return;  // drawn on the SLAM map once its frame is known
    p.pose = frame_.to_slam(p.pose);
    shown(out, "pose:TRUE_POSE", pose_json("TRUE_POSE", p));
  } else if (channel == name_("ODOMETRY")) {
    const auto p = from_lcm(decoded<mbot_lcm_msgs::odometry_t>(data));
    bus_utime_ = std::max(bus_utime_, p.utime);
    shown(out, "pose:ODOMETRY", pose_json("ODOMETRY", p));
  } else if (channel == name_("LIDAR")) {
    shown(out, "scan", scan_json(from_lcm(decoded<mbot_lcm_msgs::lidar_t>(data))));
  } else if (channel == name_("SLAM_PARTICLES")) {
    shown(out, "particles", particles_json(decoded<mbot_lcm_msgs::particles_t>(data)));
  } else if (channel == name_("SLAM_MAP")) {
    const auto m = decoded<mbot_lcm_msgs::occupancy_grid_t>(data);
    out.map = grid_from_lcm(m);
    out.map_utime = m.utime;
  } else if (channel == name_("CONTROLLER_PATH")) {
    const auto m = decoded<mbot_lcm_msgs::robot_path_t>(data);
    auto pts = nlohmann::json::array();
    for (const auto& p : from_lcm(m)) pts.push_back({num(p.x), num(p.y), num(p.theta)});
    shown(out, "path", {{"type", "path"}, {"utime", m.utime}, {"points", pts}});
  } else {
    decode_more(channel, data, out);
  }
}

void Bridge::decode_more(const std::string& channel, std::span<const uint8_t> data, Shown& out) {
  if (channel == name_("SLAM_STATUS")) {
    const auto s = slam::from_lcm(decoded<mbot_lcm_msgs::slam_status_t>(data));
    frame_.on_status(s.mode == slam::Mode::kFull           ? TruthFrame::kFull
                     : s.mode == slam::Mode::kLocalization ? TruthFrame::kLocalization
                                                           : TruthFrame::kMapping,
                     s.scans);
    shown(out, "slam_status",
          {{"type", "slam_status"},
           {"mode", slam::mode_name(s.mode)},
           {"scans", s.scans},
           {"spread_m", num(s.spread_m)},
           {"fit", num(s.fit)},
           {"global_start", s.global}});
  } else if (channel == name_("EXPLORATION_STATUS")) {
    const auto m = decoded<mbot_lcm_msgs::exploration_status_t>(data);
    shown(out, "exploration_status",
          {{"type", "exploration_status"},
           {"state", exploration_state_name(m.state)},
           {"status", m.status == 1   ? "complete"
                      : m.status == 2 ? "failed"
                                      : "in progress"}});
  } else if (channel == name_("EXPLORATION_INFO")) {
    shown(out, "exploration_info",
          exploration_info_json(decoded<mbot_lcm_msgs::exploration_info_t>(data)));
  } else if (channel == name_("MISSION_STATUS")) {
    shown(out, "mission", mission_json(decoded<mbot_lcm_msgs::mission_status_t>(data)));
  } else if (channel == name_("FORKLIFT_STATUS")) {
    const auto s = forklift::from_lcm(decoded<mbot_lcm_msgs::forklift_status_t>(data));
    shown(out, "forklift",
          {{"type", "forklift"},
           {"height_mm", num(s.height_mm)},
           {"target_mm", num(s.target_mm)},
           {"moving", s.moving},
           {"lifted_n", num(s.lifted_n)},
           {"fault", s.fault},
           {"error", s.error}});
  } else {
    decode_rest(channel, data, out);
  }
}

void Bridge::decode_rest(const std::string& channel, std::span<const uint8_t> data, Shown& out) {
  if (channel == name_("PALLET_DETECTIONS")) {
    shown(out, "detections", detections_json(decoded<mbot_lcm_msgs::pallet_detections_t>(data)));
  } else if (channel == name_("TRUE_PALLETS")) {
    if (frame_.known())
      shown(out, "true_pallets",
            true_pallets_json(decoded<mbot_lcm_msgs::pallets_t>(data), frame_));
  } else if (channel == name_("CAMERA_IMAGE")) {
    const auto m = decoded<mbot_lcm_msgs::image_t>(data);
    if (last_image_utime_ != 0 && m.utime >= last_image_utime_ &&
        m.utime - last_image_utime_ < static_cast<int64_t>(o_.image_period_s * 1e6))
      return;
    last_image_utime_ = m.utime;
    shown(out, "image", image_json(m));
  } else if (channel == name_("PLANNER_STATUS")) {
    const auto m = decoded<mbot_lcm_msgs::planner_status_t>(data);
    shown(out, "planner",
          {{"type", "planner"},
           {"utime", m.utime},
           {"request_utime", m.request_utime},
           {"found", m.found},
           {"reason", m.reason},
           {"waypoints", m.path_length},
           {"plan_ms", num(m.plan_ms)}});
  } else if (channel == name_("SIM_COLLISION")) {
    const auto m = decoded<mbot_lcm_msgs::sim_collision_t>(data);
    shown(out, "collision",
          {{"type", "collision"}, {"in_contact", m.in_contact}, {"total", m.total_collisions}});
  } else if (channel == name_("CONTROLLER_TARGET")) {  // where the controller steers
    const auto p = from_lcm(decoded<mbot_lcm_msgs::pose_xyt_t>(data));
    shown(out, "target",
          {{"type", "target"}, {"utime", p.utime}, {"x", num(p.pose.x)}, {"y", num(p.pose.y)}});
  } else if (channel == name_("PATH_REQUEST")) {  // a goal on the bus, from anyone (a page too)
    const auto p = from_lcm(decoded<mbot_lcm_msgs::pose_xyt_t>(data));
    shown(out, "goal",
          {{"type", "goal"},
           {"utime", p.utime},
           {"x", num(p.pose.x)},
           {"y", num(p.pose.y)},
           {"theta", num(p.pose.theta)}});
  } else if (channel == name_("SLAM_MODE")) {
    frame_.on_request(!slam::from_lcm(decoded<mbot_lcm_msgs::slam_mode_t>(data)).map_file.empty());
  } else if (channel == name_("MBOT_MOTOR_COMMAND")) {
    const auto m = decoded<mbot_lcm_msgs::mbot_motor_command_t>(data);
    shown(
        out, "command",
        {{"type", "command"}, {"utime", m.utime}, {"v", num(m.trans_v)}, {"w", num(m.angular_v)}});
  }
}

namespace {
double field(const nlohmann::json& j, const char* key, std::optional<double> fallback = {}) {
  const auto it = j.find(key);
  if (it == j.end() && fallback) return *fallback;
  if (it == j.end() || !it->is_number() || !std::isfinite(it->get<double>()))
    throw std::invalid_argument(std::string("needs a finite number \"") + key + "\"");
  return it->get<double>();
}
std::string text_field(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_string())
    throw std::invalid_argument(std::string("needs a string \"") + key + "\"");
  return it->get<std::string>();
}
}  // namespace

Action Bridge::on_action(const std::string& text) const {
  Action a;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  const std::string op =
      j.is_object() && j.contains("op") && j["op"].is_string() ? j["op"].get<std::string>() : "";
  a.ack = {{"type", "ack"}, {"op", op}, {"ok", false}};
  const int64_t utime = bus_utime_;
  try {
    if (op == "goal") {
      mbot_lcm_msgs::pose_xyt_t m{utime, static_cast<float>(field(j, "x")),
                                  static_cast<float>(field(j, "y")),
                                  static_cast<float>(field(j, "theta", 0.0))};
      a.channel = name_("PATH_REQUEST"), a.data = sealed(m);
      a.ack["text"] = fmt::format("goal ({:.2f}, {:.2f}) sent on {}", m.x, m.y, a.channel);
    } else if (op == "set_pose") {
      slam::ModeRequest r{slam::Mode::kLocalization,
                          "",
                          slam::SlamNode::Start::kAtPose,
                          {field(j, "x"), field(j, "y"), field(j, "theta", 0.0)}};
      a.channel = name_("SLAM_MODE"), a.data = sealed(slam::to_lcm(r, utime));
      a.ack["text"] = slam::describe(r) + " sent on " + a.channel;
    } else if (op == "slam_mode") {
      // from where SLAM last was (START_KEEP would start at the profile's initial pose)
      slam::ModeRequest r{
          slam::parse_mode(text_field(j, "mode")), "", slam::SlamNode::Start::kKeep, {}};
      if (r.mode != slam::Mode::kMapping && slam_pose_)
        r.start = slam::SlamNode::Start::kAtPose, r.pose = *slam_pose_;
      a.channel = name_("SLAM_MODE"), a.data = sealed(slam::to_lcm(r, utime));
      a.ack["text"] = slam::describe(r) + " sent on " + a.channel;
    } else if (op == "drive") {
      const double v = std::clamp(field(j, "v"), -o_.max_drive_v, o_.max_drive_v);
      const double w = std::clamp(field(j, "w"), -o_.max_drive_w, o_.max_drive_w);
      mbot_lcm_msgs::mbot_motor_command_t m{utime, static_cast<float>(v), static_cast<float>(w)};
      a.channel = name_("MBOT_MOTOR_COMMAND"), a.data = sealed(m);
      a.ack["text"] = fmt::format("drive {:.2f} m/s, {:.2f} rad/s", v, w);
    } else if (op == "mission") {  // start (resume) or stop (pause) a task's mission
      const std::string what = text_field(j, "command");
      if (what != "pause" && what != "resume")
        throw std::invalid_argument("mission command \"" + what + "\" (pause, resume)");
      mbot_lcm_msgs::mission_command_t m{utime, what};
      a.channel = name_("MISSION_COMMAND"), a.data = sealed(m);
      a.ack["text"] = "mission " + what + " sent on " + a.channel;
    } else if (op == "forks") {
      forklift::ForkliftCommand c;
      if (j.contains("name"))
        c.name = text_field(j, "name");
      else
        c.height_mm = field(j, "height_mm");
      a.channel = name_("FORKLIFT_COMMAND"), a.data = sealed(forklift::to_lcm(c, utime));
      a.ack["text"] = "forks " + (c.name.empty() ? fmt::format("{:.0f} mm", c.height_mm) : c.name);
    } else {
      throw std::invalid_argument(op.empty() ? "not an action (JSON with \"op\")"
                                             : "no action \"" + op + "\"");
    }
    a.ack["ok"] = true;
  } catch (const std::exception& e) {
    a.channel.clear(), a.data.clear();
    a.ack["text"] = e.what();
  }
  return a;
}

}  // namespace mbot::viewer
