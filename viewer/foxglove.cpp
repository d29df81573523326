#include "viewer/foxglove.hpp"

namespace mbot::viewer {

std::string FoxgloveSession::server_info(const std::string& name) const {
  return nlohmann::json{{"op", "serverInfo"},
                        {"name", name},
                        {"capabilities", nlohmann::json::array()},
                        {"supportedEncodings", {"json"}},
                        {"metadata", nlohmann::json::object()}}
      .dump();
}

nlohmann::json FoxgloveSession::advertised(const Channel& c) {
  return {{"id", c.id},         {"topic", c.topic},
          {"encoding", "json"}, {"schemaName", c.schema_name},
          {"schema", c.schema}, {"schemaEncoding", "jsonschema"}};
}

std::string FoxgloveSession::advertise_all() const {
  if (by_topic_.empty()) return "";
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& [topic, c] : by_topic_) channels.push_back(advertised(c));
  return nlohmann::json{{"op", "advertise"}, {"channels", channels}}.dump();
}

std::pair<int, std::optional<std::string>> FoxgloveSession::channel(const std::string& topic,
                                                                    const std::string& schema_name,
                                                                    const std::string& schema) {
  auto it = by_topic_.find(topic);
  if (it != by_topic_.end()) return {it->second.id, std::nullopt};
  const Channel c{next_channel_++, topic, schema_name, schema};
  by_topic_.emplace(topic, c);
  topic_of_[c.id] = topic;
  return {c.id, nlohmann::json{{"op", "advertise"}, {"channels", {advertised(c)}}}.dump()};
}

namespace {
std::string status(int level, const std::string& message) {
  return nlohmann::json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}
}  // namespace

std::string FoxgloveSession::on_client_text(int client, const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  const std::string op =
      j.is_object() && j.contains("op") && j["op"].is_string() ? j["op"].get<std::string>() : "";
  auto& mine = subs_[client];
  if (op == "subscribe" && j.contains("subscriptions") && j["subscriptions"].is_array()) {
    std::string problems;
    for (const auto& s : j["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") ||
          !s["id"].is_number_integer() || !s["channelId"].is_number_integer()) {
        problems += " a subscription without integer id and channelId;";
        continue;
      }
      const int id = s["id"].get<int>(), ch = s["channelId"].get<int>();
      if (!topic_of_.count(ch))
        problems += " no channel " + std::to_string(ch) + ";";
      else if (mine.count(id))
        problems += " subscription " + std::to_string(id) + " exists;";
      else
        mine[id] = ch;
    }
    return problems.empty() ? "" : status(1, "subscribe:" + problems);
  }
  if (op == "unsubscribe" && j.contains("subscriptionIds") && j["subscriptionIds"].is_array()) {
    for (const auto& id : j["subscriptionIds"])
      if (id.is_number_integer()) mine.erase(id.get<int>());
    return "";
  }
  return status(2, op.empty()
                       ? "not a protocol message (JSON with \"op\")"
                       : "unsupported op \"" + op + "\" (this server: subscribe, unsubscribe)");
}

void FoxgloveSession::on_client_closed(int client) { subs_.erase(client); }

bool FoxgloveSession::subscribed(int channel_id) const {
  for (const auto& [client, subs] : subs_)
    for (const auto& [id, ch] : subs)
      if (ch == channel_id) return true;
  return false;
}

std::string FoxgloveSession::message_data(uint32_t subscription, uint64_t timestamp_ns,
                                          const std::string& payload) {
  std::string b(13, '\0');
  b[0] = 0x01;
  for (int i = 0; i < 4; ++i) b[1 + i] = static_cast<char>((subscription >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) b[5 + i] = static_cast<char>((timestamp_ns >> (8 * i)) & 0xff);
  return b + payload;
}

std::vector<FoxgloveSession::Frame> FoxgloveSession::frames(int channel_id, uint64_t timestamp_ns,
                                                            const std::string& json) const {
  std::vector<Frame> out;
  for (const auto& [client, subs] : subs_)
    for (const auto& [id, ch] : subs)
      if (ch == channel_id)
        out.push_back({client, id, message_data(static_cast<uint32_t>(id), timestamp_ns, json)});
  return out;
}

}  // namespace mbot::viewer
