// LCM event log parsing with every length bounded (see lcm_log.hpp).
#include "common/lcm_log.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace mbot {

namespace {
uint32_t be32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) << 24 | static_cast<uint32_t>(p[1]) << 16 |
         static_cast<uint32_t>(p[2]) << 8 | p[3];
}
int64_t be64(const uint8_t* p) {
  return static_cast<int64_t>(static_cast<uint64_t>(be32(p)) << 32 | be32(p + 4));
}
}  // namespace

LcmLogParser::LcmLogParser(std::istream& in, uint64_t size) : in_(in), size_(size) {}

bool LcmLogParser::read_at(uint64_t pos, void* dst, uint64_t n) {
  if (pos > size_ || n > size_ - pos) return false;
  if (pos != stream_pos_ || !in_) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos));
  }
  in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
  const auto got = static_cast<uint64_t>(in_.gcount());
  stream_pos_ = pos + got;
  return got == n;
}

bool LcmLogParser::find_sync() {
  uint8_t buf[4096];
  while (size_ - pos_ >= 4) {
    const uint64_t n = std::min<uint64_t>(sizeof buf, size_ - pos_);
    if (!read_at(pos_, buf, n)) break;
    for (uint64_t i = 0; i + 4 <= n; ++i) {
      if (be32(buf + i) == kSync) {
        skipped_ += i;
        pos_ += i;
        return true;
      }
    }
    skipped_ += n - 3;
    pos_ += n - 3;
  }
  skipped_ += size_ - pos_;
  pos_ = size_;
  return false;
}

bool LcmLogParser::try_record(LogRecord& out) {
  uint8_t h[kHeaderBytes];
  if (!read_at(pos_, h, kHeaderBytes)) {
    last_bad_ = fmt::format("the record header at byte {} is cut off ({} of {} bytes)", pos_,
                            size_ - pos_, kHeaderBytes);
    return false;
  }
  const auto chan_len = static_cast<int32_t>(be32(h + 20));
  const auto data_len = static_cast<int32_t>(be32(h + 24));
  if (chan_len <= 0 || chan_len >= kMaxChannel || data_len < 0) {
    last_bad_ = fmt::format("the record at byte {} has impossible lengths (channel {}, data {})",
                            pos_, chan_len, data_len);
    return false;
  }
  const uint64_t body = pos_ + kHeaderBytes;
  const uint64_t left = size_ - body;
  if (static_cast<uint64_t>(chan_len) + static_cast<uint64_t>(data_len) > left) {
    std::string chan;
    if (static_cast<uint64_t>(chan_len) <= left) {
      chan.resize(static_cast<size_t>(chan_len));
      if (read_at(body, chan.data(), chan.size())) chan = " on " + chan;
    }
    const uint64_t have = left > static_cast<uint64_t>(chan_len) ? left - chan_len : 0;
    last_bad_ = fmt::format("the record at byte {}{} is cut off: {} of {} data bytes", pos_, chan,
                            have, data_len);
    return false;
  }
  out.eventnum = be64(h + 4);
  out.timestamp = be64(h + 12);
  out.channel.resize(static_cast<size_t>(chan_len));
  out.data.resize(static_cast<size_t>(data_len));
  if (!read_at(body, out.channel.data(), out.channel.size()) ||
      !read_at(body + chan_len, out.data.data(), out.data.size())) {
    last_bad_ = fmt::format("the record at byte {} could not be read", pos_);
    return false;
  }
  pos_ = body + chan_len + data_len;
  return true;
}

std::optional<LogRecord> LcmLogParser::next() {
  while (pos_ < size_) {
    if (!find_sync()) break;
    LogRecord r;
    if (try_record(r)) {
      ++records_;
      last_bad_.clear();
      skipped_after_last_ = skipped_;
      return r;
    }
    ++pos_;  // not a record after all: look for the next sync word past this one
    ++skipped_;
  }
  if (!last_bad_.empty()) {
    end_problem_ = last_bad_;
  } else if (skipped_ > skipped_after_last_) {
    end_problem_ = fmt::format("{} bytes after the last whole record are not a record",
                               skipped_ - skipped_after_last_);
  }
  return std::nullopt;
}

}  // namespace mbot
