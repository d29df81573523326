// Fault decisions and lockstep bookkeeping (see fault_injector.hpp).
#include "faults/fault_injector.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mbot::faults {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream ss(s);
  std::string p;
  while (std::getline(ss, p, sep)) parts.push_back(p);
  if (!s.empty() && s.back() == sep) parts.push_back("");
  return parts;
}

double number(const std::string& text, const std::string& what, double lo, double hi) {
  double v = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || p != end || !std::isfinite(v) || v < lo || v > hi)
    throw std::invalid_argument(
        fmt::format("fault: {} '{}' is not a number in [{}, {}]", what, text, lo, hi));
  return v;
}

const std::map<std::string, FaultKind>& kinds() {
  static const std::map<std::string, FaultKind> k = {
      {"none", FaultKind::kNone},         {"drop", FaultKind::kDrop},
      {"delay", FaultKind::kDelay},       {"duplicate", FaultKind::kDuplicate},
      {"reorder", FaultKind::kReorder},   {"corrupt", FaultKind::kCorrupt},
      {"offset", FaultKind::kClockOffset}};
  return k;
}

}  // namespace

FaultSpec parse_fault(const std::string& text) {
  const auto parts = split(text, ':');
  const auto it = parts.empty() ? kinds().end() : kinds().find(parts[0]);
  if (it == kinds().end())
    throw std::invalid_argument(fmt::format(
        "fault: '{}' is not a fault (none, drop:CHANNELS:P, delay:CHANNELS:MEAN_S:JITTER_S, "
        "duplicate:CHANNELS:P, reorder:CHANNELS:P, corrupt:CHANNELS:P, offset:CHANNELS:S)",
        text));
  FaultSpec f;
  f.kind = it->second;
  const size_t want = f.kind == FaultKind::kNone ? 1 : f.kind == FaultKind::kDelay ? 4 : 3;
  if (parts.size() != want)
    throw std::invalid_argument(
        fmt::format("fault: '{}' has {} fields, {} wants {}", text, parts.size(), parts[0], want));
  if (f.kind == FaultKind::kNone) return f;
  if (parts[1].empty()) throw std::invalid_argument("fault: no channels in '" + text + "'");
  if (parts[1] != "all") {
    for (const auto& c : split(parts[1], ','))
      if (c.empty())
        throw std::invalid_argument("fault: an empty channel name in '" + text + "'");
      else
        f.channels.push_back(c);
  }
  switch (f.kind) {
    case FaultKind::kDelay:
      f.delay_s = number(parts[2], "delay", 0, 10);
      f.jitter_s = number(parts[3], "jitter", 0, f.delay_s);
      break;
    case FaultKind::kClockOffset:
      f.offset_s = number(parts[2], "offset", -1000, 1000);
      break;
    default:
      f.probability = number(parts[2], "probability", 0, 1);
  }
  return f;
}

std::string describe(const FaultSpec& f) {
  std::string chans = "every channel";
  if (!f.channels.empty()) {
    chans.clear();
    for (const auto& c : f.channels) chans += (chans.empty() ? "" : ",") + c;
  }
  switch (f.kind) {
    case FaultKind::kNone:
      return "no faults";
    case FaultKind::kDrop:
      return fmt::format("{:.0f}% of {} lost", 100 * f.probability, chans);
    case FaultKind::kDelay:
      return fmt::format("{} delayed {:.0f} +- {:.0f} ms", chans, 1e3 * f.delay_s,
                         1e3 * f.jitter_s);
    case FaultKind::kDuplicate:
      return fmt::format("{:.0f}% of {} duplicated", 100 * f.probability, chans);
    case FaultKind::kReorder:
      return fmt::format("{:.0f}% of {} overtaken by the next", 100 * f.probability, chans);
    case FaultKind::kCorrupt:
      return fmt::format("{:.0f}% of {} with corrupted bytes", 100 * f.probability, chans);
    case FaultKind::kClockOffset:
      return fmt::format("{} stamped {:+.3f} s off", chans, f.offset_s);
  }
  return "?";
}

std::optional<int64_t> Outgoing::seen_utime() const {
  if (corrupted || !msg.utime) return std::nullopt;
  return *msg.utime + shift_us;
}

Injector::Injector(FaultSpec spec, std::set<std::string> faultable, uint64_t seed, int64_t start_us)
    : spec_(std::move(spec)), faultable_(std::move(faultable)), seed_(seed), start_us_(start_us) {
  for (const auto& c : spec_.channels)
    if (!faultable_.count(c))
      throw std::invalid_argument(
          fmt::format("fault: {} is not a channel the injector relays and may fault", c));
}

bool Injector::faulted(const std::string& channel) const {
  if (spec_.kind == FaultKind::kNone || !faultable_.count(channel)) return false;
  return spec_.channels.empty() ||
         std::find(spec_.channels.begin(), spec_.channels.end(), channel) != spec_.channels.end();
}

std::mt19937_64& Injector::rng_for(const std::string& channel) {
  auto it = rngs_.find(channel);
  if (it == rngs_.end()) {
    uint64_t h = 14695981039346656037ull;  // FNV-1a of the name: the same on every platform
    for (const unsigned char c : channel) h = (h ^ c) * 1099511628211ull;
    std::seed_seq seq{static_cast<uint32_t>(seed_), static_cast<uint32_t>(seed_ >> 32),
                      static_cast<uint32_t>(h), static_cast<uint32_t>(h >> 32)};
    it = rngs_.emplace(channel, std::mt19937_64(seq)).first;
  }
  return it->second;
}

bool Injector::chance(std::mt19937_64& rng, double p) {
  return p > 0 && std::uniform_real_distribution<double>(0, 1)(rng) < p;
}

void Injector::count_out(std::vector<Outgoing>& outs) {
  for (const auto& o : outs) ++counts_[o.msg.channel].out;
}

std::vector<Outgoing> Injector::on_message(Message m, int64_t now_us) {
  auto& n = counts_[m.channel];
  ++n.in;
  std::vector<Outgoing> outs;
  const std::string ch = m.channel;
  if (now_us < start_us_ || !faulted(ch)) {
    outs.push_back({std::move(m), 0, false, true});
    count_out(outs);
    return outs;
  }
  auto& rng = rng_for(ch);
  switch (spec_.kind) {
    case FaultKind::kNone:
      break;
    case FaultKind::kDrop:
      if (chance(rng, spec_.probability)) {
        ++n.dropped;
        return outs;
      }
      outs.push_back({std::move(m), 0, false, true});
      break;
    case FaultKind::kDelay: {
      const double d =
          spec_.delay_s + spec_.jitter_s * std::uniform_real_distribution<double>(-1, 1)(rng);
      int64_t due = now_us + std::llround(std::max(0.0, d) * 1e6);
      auto& last = last_due_[ch];
      due = std::max(due, last);  // the link keeps its order: nothing overtakes
      last = due;
      ++n.delayed;
      delayed_.push_back({due, seq_++, {std::move(m), 0, false, false}});
      return on_time(now_us);  // due now when the delay rounds to 0
    }
    case FaultKind::kDuplicate: {
      const bool twice = chance(rng, spec_.probability);
      outs.push_back({m, 0, false, true});
      if (twice) {
        ++n.duplicated;
        outs.push_back({std::move(m), 0, false, false});
      }
      break;
    }
    case FaultKind::kReorder: {
      auto held = reorder_held_.find(ch);
      const bool hold = held == reorder_held_.end() && chance(rng, spec_.probability);
      if (hold) {
        ++n.reordered;
        reorder_held_[ch] = {now_us, seq_++, {std::move(m), 0, false, false}};
        return outs;
      }
      outs.push_back({std::move(m), 0, false, true});
      if (held != reorder_held_.end()) {  // the held one comes after the one that overtook it
        outs.push_back(std::move(held->second.out));
        reorder_held_.erase(held);
      }
      break;
    }
    case FaultKind::kCorrupt: {
      if (!chance(rng, spec_.probability) || m.data.empty()) {
        outs.push_back({std::move(m), 0, false, true});
        break;
      }
      ++n.corrupted;
      for (int i = 0, flips = 1 + static_cast<int>(rng() % 4); i < flips; ++i)  // 1-4 bytes
        m.data[rng() % m.data.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
      outs.push_back({std::move(m), 0, true, false});
      break;
    }
    case FaultKind::kClockOffset: {
      if (!m.utime) {
        outs.push_back({std::move(m), 0, false, true});
        break;
      }
      ++n.shifted;
      outs.push_back({std::move(m), std::llround(spec_.offset_s * 1e6), false, false});
      break;
    }
  }
  count_out(outs);
  return outs;
}

std::vector<Outgoing> Injector::on_time(int64_t now_us) {
  std::vector<Outgoing> outs;
  // A message held for reordering that nothing overtook within half a second goes on.
  for (auto it = reorder_held_.begin(); it != reorder_held_.end();) {
    if (now_us - it->second.due_us >= 500'000) {
      outs.push_back(std::move(it->second.out));
      it = reorder_held_.erase(it);
    } else {
      ++it;
    }
  }
  std::sort(delayed_.begin(), delayed_.end(), [](const Held& a, const Held& b) {
    return a.due_us != b.due_us ? a.due_us < b.due_us : a.seq < b.seq;
  });
  size_t k = 0;
  while (k < delayed_.size() && delayed_[k].due_us <= now_us) outs.push_back(delayed_[k++].out);
  delayed_.erase(delayed_.begin(), delayed_.begin() + static_cast<std::ptrdiff_t>(k));
  count_out(outs);
  return outs;
}

AckLedger::AckLedger(std::set<std::string> participants) : participants_(std::move(participants)) {}

void AckLedger::begin_tick(int64_t utime) {
  if (utime == tick_) return;
  tick_ = utime;
  acked_.clear();
}

void AckLedger::expect(const std::string& participant, int64_t utime) {
  ++expected_[{participant, utime}];
}

void AckLedger::on_ack(const std::string& participant, int64_t utime) {
  if (utime == tick_ && participants_.count(participant)) acked_.insert(participant);
  const auto it = expected_.find({participant, utime});
  if (it != expected_.end() && --it->second <= 0) expected_.erase(it);
}

bool AckLedger::complete() const {
  return tick_ >= 0 && acked_.size() == participants_.size() && expected_.empty();
}

std::string AckLedger::missing() const {
  std::string s;
  for (const auto& p : participants_)
    if (!acked_.count(p)) s += (s.empty() ? "" : ", ") + p;
  for (const auto& [k, n] : expected_)
    s += fmt::format("{}{} x{} for t={}", s.empty() ? "" : ", ", k.first, n, k.second);
  return s;
}

}  // namespace mbot::faults
