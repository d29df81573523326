// What `./mbot slam` writes after a replay: DIR/map.map, map.pgm + map.yaml, map.png (map, our
// trajectory, ground truth in the SLAM frame), trajectory.txt; and, with ground truth, the error
// table of our poses beside the log's own SLAM_POSE (printed, and as JSON).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "slam/replay.hpp"
#include "slam/slam.hpp"

namespace mbot::slam {

/// Writes the files into dir (created).
void write_replay_outputs(const Slam& slam, const std::string& dir, const SensorLog& log,
                          const ReplayResult& r);

/// Prints the scan counts and, with ground truth, the error table; returns the JSON summary
/// (scans, processed, wall_s, ours, log_slam).
nlohmann::json report_replay(const Slam& slam, const SensorLog& log, const ReplayResult& r,
                             double wall_s);

}  // namespace mbot::slam
