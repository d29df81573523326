// The fault injector's relay (see relay_lcm.hpp).
#include "faults/relay_lcm.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/json_text.hpp"
#include "common/lcm_types_lcm.hpp"

namespace mbot::faults {

namespace {

std::vector<std::string> names(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string p;
  while (std::getline(ss, p, ','))
    if (!p.empty()) out.push_back(p);
  return out;
}

std::set<std::string> faultable(const RelayOptions& o) {
  std::set<std::string> s(o.relay.begin(), o.relay.end());
  for (const auto& p : o.protect) s.erase(p);
  return s;
}

}  // namespace

Relay::Relay(Bus& bus, const RelayOptions& o, const std::string& lockstep)
    : bus_(bus),
      o_(o),
      lockstep_(lockstep),
      injector_(parse_fault(o.fault), faultable(o), o.seed,
                static_cast<int64_t>(o.start_after_s * 1e6)),
      ledger_(std::set<std::string>(o.participants.begin(), o.participants.end())) {
  const std::set<std::string> relayed(o.relay.begin(), o.relay.end());
  for (const auto& p : o.protect)
    if (!relayed.count(p))
      throw std::invalid_argument("--protect " + p + " is not a relayed channel");
  if (!relayed.count(o.clock))
    throw std::invalid_argument("the clock channel " + o.clock + " is not relayed");
  for (const auto& t : o.triggers) {
    const auto eq = t.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--trigger '" + t + "' is not CHANNEL=NAME[,NAME]");
    const std::string ch = t.substr(0, eq);
    if (!relayed.count(ch))
      throw std::invalid_argument("--trigger " + ch + " is not a relayed channel");
    for (const auto& n : names(t.substr(eq + 1))) {
      if (std::find(o.participants.begin(), o.participants.end(), n) == o.participants.end())
        throw std::invalid_argument("--trigger " + t + ": " + n + " is not a --participants name");
      triggers_[ch].push_back(n);
    }
  }
  for (const auto& ch : o.relay) {
    raw_to_channel_[ch + o.raw_suffix] = ch;
    bus_.subscribe_raw(ch + o.raw_suffix, [this](const std::string& raw, const uint8_t* d,
                                                 size_t n) { on_raw(raw, d, n); });
  }
  bus_.subscribe<mbot_lcm_msgs::sim_ack_t>("SIM_ACK", [this](const auto& m) {
    if (m.participant == lockstep_) return;
    ledger_.on_ack(m.participant, m.utime);
    try_ack();
  });
  spdlog::info("faults: {} ({} channels relayed, seed {})", describe(injector_.spec()),
               o.relay.size(), o.seed);
}

void Relay::send(const Outgoing& o) {
  std::vector<uint8_t> data = o.msg.data;
  if (o.shift_us != 0) lcm_shift_utime(data, o.shift_us);
  const auto t = triggers_.find(o.msg.channel);
  if (!o.original && t != triggers_.end() && !lockstep_.empty())
    if (const auto u = o.seen_utime()) {
      for (const auto& p : t->second) ledger_.expect(p, *u);
      if (expect_since_ < 0) expect_since_ = wall_s_;
    }
  bus_.publish_raw(o.msg.channel, data);
}

void Relay::on_raw(const std::string& raw, const uint8_t* d, size_t n) {
  const std::string& ch = raw_to_channel_.at(raw);
  Message m{ch, std::vector<uint8_t>(d, d + n), lcm_utime_of(std::span(d, n))};
  if (ch == o_.clock && m.utime) {
    if (*m.utime > ledger_.tick()) {
      now_us_ = *m.utime;
      ledger_.begin_tick(now_us_);
      acked_ = false;
      for (const auto& o : injector_.on_time(now_us_)) send(o);
    } else if (*m.utime == ledger_.tick() && acked_ && !lockstep_.empty()) {
      publish_ack(bus_, "SIM_ACK", now_us_, lockstep_);  // a repeated tick (start-up)
    }
  }
  const auto utime = m.utime;
  bool delivered = false;
  for (const auto& o : injector_.on_message(std::move(m), now_us_)) {
    delivered = delivered || o.original;
    send(o);
  }
  const auto t = triggers_.find(ch);
  if (!delivered && utime && t != triggers_.end() && !lockstep_.empty()) {
    // Its receivers will not handle it now: the tick must not wait for them.
    for (const auto& p : t->second) {
      publish_ack(bus_, "SIM_ACK", *utime, p);
      ledger_.on_ack(p, *utime);
      ++impersonated_;
    }
  }
  try_ack();
}

void Relay::try_ack() {
  if (lockstep_.empty() || acked_ || !ledger_.complete()) return;
  publish_ack(bus_, "SIM_ACK", ledger_.tick(), lockstep_);
  acked_ = true;
  expect_since_ = -1;
}

void Relay::poll(double wall_s) {
  wall_s_ = wall_s;
  if (!ledger_.expecting()) {
    expect_since_ = -1;
    return;
  }
  if (expect_since_ < 0) expect_since_ = wall_s;
  if (wall_s - expect_since_ < o_.ack_timeout_s) return;
  if (timeouts_++ < 5)
    spdlog::warn("faults: t={:.2f} s: no acknowledgement from {} after {:.1f} s; going on",
                 now_us_ * 1e-6, ledger_.missing(), o_.ack_timeout_s);
  ledger_.give_up_expected();
  expect_since_ = -1;
  try_ack();
}

int64_t Relay::dropped() const {
  int64_t n = 0;
  for (const auto& [ch, c] : injector_.counts()) n += c.dropped;
  return n;
}

std::string Relay::summary() const {
  int64_t in = 0, out = 0, faulted = 0;
  for (const auto& [ch, c] : injector_.counts()) {
    in += c.in, out += c.out;
    faulted += c.dropped + c.delayed + c.duplicated + c.reordered + c.corrupted + c.shifted;
  }
  return fmt::format(
      "{} messages in, {} out, {} faulted ({} dropped), {} acknowledged for "
      "receivers, {} waits given up",
      in, out, faulted, dropped(), impersonated_, timeouts_);
}

void Relay::write_report(const std::string& path) const {
  nlohmann::json j;
  j["fault"] = o_.fault;
  j["description"] = describe(injector_.spec());
  j["seed"] = o_.seed;
  j["messages_dropped"] = dropped();
  j["acks_for_receivers"] = impersonated_;
  j["ack_waits_given_up"] = timeouts_;
  auto& per = j["channels"];
  per = nlohmann::json::object();
  for (const auto& [ch, c] : injector_.counts())
    per[ch] = {{"in", c.in},
               {"out", c.out},
               {"dropped", c.dropped},
               {"delayed", c.delayed},
               {"duplicated", c.duplicated},
               {"reordered", c.reordered},
               {"corrupted", c.corrupted},
               {"shifted", c.shifted}};
  std::ofstream f(path);
  f << json_text(j, 1) << "\n";
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace mbot::faults
