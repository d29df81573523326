// LCM bus and log helpers.
#include "common/bus_lcm.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <mbot_lcm_msgs/sim_ack_t.hpp>

#include "common/lcm_log.hpp"

namespace mbot {

void ProcessFlags::add_to(CLI::App& app, const std::string& lockstep_help) {
  if (!lockstep_help.empty()) app.add_option("--lockstep", lockstep, lockstep_help);
  app.add_option("--lcm-url", url, "LCM provider URL");
  app.add_option("--channel", channel_overrides, "channel override NAME=CHANNEL (repeatable)");
}

Bus::Bus(const std::string& url) : lcm_(url) {
  if (!lcm_.good()) throw std::runtime_error(fmt::format("cannot open LCM bus '{}'", url));
}

bool Bus::handle(int timeout_ms) { return lcm_.handleTimeout(timeout_ms) >= 0; }

void Bus::note_bad(const std::string& channel, const char* type, uint32_t size) {
  ++bad_messages_;
  if (warned_.insert(channel).second) {
    spdlog::warn(
        "dropping undecodable message on {} ({} bytes, expected {}); further drops on this "
        "channel are counted silently",
        channel, size, type);
  }
}

void Bus::note_bad(const std::string& channel, const std::string& why) {
  ++bad_messages_;
  if (warned_.insert(channel).second)
    spdlog::warn(
        "dropping a malformed message on {}: {}; further drops on this channel are counted "
        "silently",
        channel, why);
}

struct LogReader::Impl {
  std::ifstream in;
  std::optional<LcmLogParser> parser;
};

LogReader::LogReader(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  impl_->in.open(path, std::ios::binary);
  if (ec || !impl_->in) throw std::runtime_error(fmt::format("{}: cannot open LCM log", path));
  impl_->parser.emplace(impl_->in, size);
}
LogReader::~LogReader() = default;

std::optional<LogEvent> LogReader::next() {
  auto r = impl_->parser->next();
  if (!r) return std::nullopt;
  ++n_;
  return LogEvent{r->timestamp, std::move(r->channel), std::move(r->data)};
}

std::string LogReader::end_problem() const {
  const auto& p = impl_->parser->end_problem();
  return p.empty() ? p : fmt::format("{}: {} (after {} whole events)", path_, p, n_);
}

namespace {
std::atomic<bool> g_stop{false};
void on_stop_signal(int) { g_stop = true; }
}  // namespace

const std::atomic<bool>& install_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  return g_stop;
}

void publish_ack(Bus& bus, const std::string& channel, int64_t utime,
                 const std::string& participant) {
  if (participant.empty()) return;
  mbot_lcm_msgs::sim_ack_t a{};
  a.utime = utime;
  a.participant = participant;
  bus.publish(channel, a);
}

std::map<std::string, std::string> parse_channel_overrides(const std::vector<std::string>& args) {
  std::map<std::string, std::string> out;
  for (const auto& a : args) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
      throw std::invalid_argument(
          fmt::format("bad channel override '{}', expected NAME=CHANNEL", a));
    out[a.substr(0, eq)] = a.substr(eq + 1);
  }
  return out;
}

ChannelNames::ChannelNames(const std::vector<std::string>& overrides,
                           std::initializer_list<const char*> used) {
  for (const char* n : used) names_[n] = n;
  for (const auto& [from, to] : parse_channel_overrides(overrides)) {
    auto it = names_.find(from);
    if (it == names_.end()) {
      std::string known;
      for (const auto& [n, _] : names_) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument(
          fmt::format("channel override '{}={}': this process uses no channel {} (it uses {})",
                      from, to, from, known));
    }
    it->second = to;
  }
}

const std::string& ChannelNames::operator()(const std::string& name) const {
  auto it = names_.find(name);
  if (it == names_.end())
    throw std::logic_error("channel " + name + " is not in the process's list");
  return it->second;
}

}  // namespace mbot
