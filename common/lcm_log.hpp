// LCM event log files (the format lcm-logger writes: big-endian records of a sync word
// 0xEDA1DA01, event number int64, timestamp int64, channel length int32, data length int32, then
// the channel name and the data), read without trusting a length. LCM's own reader allocates what
// a record's header claims and ends silently at a truncated or corrupt record; this one bounds
// every length by what is left of the file, skips garbage between records (resynchronising on the
// sync word, as lcm-logplayer does, and counting what it skipped) and says why a log ended early:
// a copy interrupted or a robot that lost power leaves a last record cut off.
#pragma once

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace mbot {

struct LogRecord {
  int64_t eventnum = 0;
  int64_t timestamp = 0;  ///< the logging computer's clock, microseconds
  std::string channel;
  std::vector<uint8_t> data;
};

class LcmLogParser {
 public:
  static constexpr uint32_t kSync = 0xEDA1DA01;
  static constexpr int32_t kMaxChannel = 1000;  ///< LCM's own reader refuses longer names too
  static constexpr int kHeaderBytes = 28;

  /// in: the log, positioned at its start; size: its length in bytes (bounds every record).
  LcmLogParser(std::istream& in, uint64_t size);

  /// The next whole record, or nullopt at the end of the log.
  std::optional<LogRecord> next();

  /// After next() returned nullopt: "" when the log ended after a whole record, else what ended
  /// it early ("the last record, on LIDAR at byte 1234, is cut off: 812 of 1704 data bytes").
  const std::string& end_problem() const { return end_problem_; }
  /// Bytes skipped between records (garbage, or records with impossible lengths).
  uint64_t skipped_bytes() const { return skipped_; }
  int64_t records() const { return records_; }

 private:
  bool read_at(uint64_t pos, void* dst, uint64_t n);
  /// Moves pos_ to the next sync word at or after pos_; false at the end of the file.
  bool find_sync();
  /// A record at pos_ (sync already matched): true and out filled, or false (bad header, cut).
  bool try_record(LogRecord& out);

  std::istream& in_;
  uint64_t size_ = 0, pos_ = 0, skipped_ = 0, skipped_after_last_ = 0;
  uint64_t stream_pos_ = 0;  ///< where the stream is, to seek only when a read jumps
  int64_t records_ = 0;
  std::string end_problem_, last_bad_;
};

}  // namespace mbot
