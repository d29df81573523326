// CARMEN log reader (FLASER and ODOM lines) and Kümmerle et al. 2009 relations files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "slam/scan.hpp"

namespace mbot::slam {

struct CarmenScan {
  double timestamp = 0;  ///< ipc timestamp (s)
  LaserScan scan;        ///< thetas in the course convention (world = pose.theta - theta)
  Pose2 odom;            ///< the FLASER line's odometry pose
};

struct CarmenLog {
  std::vector<CarmenScan> scans;
  int64_t bad_lines = 0, other_lines = 0;
  std::string first_bad;
};

/// Reads FLASER lines (`FLASER n r1..rn x y th odom_x odom_y odom_th ipc_ts host logger_ts`).
/// Beams are spread evenly over fov_deg centered ahead, from -fov/2 (Intel/SICK: 180 beams over 180
/// degrees from -90). Malformed lines are
/// counted and skipped. Throws std::runtime_error when the file cannot be read.
CarmenLog read_carmen(const std::string& path, double fov_deg = 180.0);

struct Relation {
  double t1, t2;
  Pose2 delta;  ///< x, y, yaw of pose(t2) relative to pose(t1)
};
struct RelationsFile {
  std::vector<Relation> relations;
  int64_t bad_lines = 0;
};
RelationsFile read_relations(const std::string& path);

struct TimedPoseD {
  double t;
  Pose2 pose;
};
/// A trajectory file (`./mbot slam` writes trajectory.txt): "time x y theta" per line, time in
/// seconds or (above 1e12) microseconds, '#' comments. Lines that do not parse are counted.
struct TrajectoryFile {
  std::vector<TimedPoseD> poses;
  int64_t bad_lines = 0;
};
TrajectoryFile read_trajectory(const std::string& path);

struct RelationErrors {
  int used = 0, unmatched = 0;
  double trans_mean = 0, trans_std = 0, trans_max = 0, trans2_mean = 0, trans2_std = 0,
         trans2_max = 0;
  double rot_mean_deg = 0, rot_std_deg = 0, rot_max_deg = 0, rot2_mean = 0, rot2_std = 0,
         rot2_max = 0;
};
/// The Kümmerle et al. 2009 metric: for each relation, the error of the estimated relative pose
/// against the reference one. Trajectory timestamps must match relation timestamps within tol.
RelationErrors evaluate_relations(const std::vector<TimedPoseD>& traj,
                                  const std::vector<Relation>& rel, double tol = 1e-3);

}  // namespace mbot::slam
