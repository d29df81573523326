// SLAM's state on disk, so that a restarted slam process (killed, crashed) resumes from its map
// and pose instead of an empty map. Written atomically (a temporary file renamed over the old
// one); read strictly (a bad file is refused with the reason, never half-loaded).
//
// File: a text header, then the map's cells and (when the home map is frozen) the frozen mask,
// one byte per cell:
//   mbot-slam-checkpoint 2
//   mode full
//   utime 12345678
//   pose X Y THETA        the estimate at utime
//   odom X Y THETA        the odometry at utime (its frame survives a restart of slam alone)
//   processed N
//   likelihood SLOW FAST  augmented MCL's averages (0 0: none yet; version 1 has no such line)
//   grid W H RESOLUTION ORIGIN_X ORIGIN_Y
//   frozen 0|1
//   <W*H cells (int8 log-odds)><W*H frozen flags, when frozen 1>
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "slam/slam.hpp"

namespace mbot::slam {

struct SlamCheckpoint {
  Mode mode = Mode::kFull;
  int64_t utime = 0;
  Pose2 pose, odom;
  int64_t processed = 0;
  ParticleFilter::Averages averages;
  OccupancyGrid map;
  std::vector<uint8_t> frozen;  ///< empty, or one flag per cell
};

/// Throws std::runtime_error when the file cannot be written.
void write_checkpoint(const SlamCheckpoint& c, const std::string& path);
/// Throws std::runtime_error (with the path and what is wrong) for a missing, cut or bad file.
SlamCheckpoint read_checkpoint(const std::string& path);

}  // namespace mbot::slam
