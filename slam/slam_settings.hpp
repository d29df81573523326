// The SLAM settings table: every field of SlamOptions (and of its mapper, particle filter,
// likelihood field and scan matcher) once, with its profile key, flag and meaning. Profiles:
// config/slam/*.toml (mbot: the MBot-class defaults; sim: the simulator; explore: sim plus the
// home anchoring exploration uses; carmen: CARMEN-era robots such as Intel).
#pragma once

#include "common/settings.hpp"
#include "slam/slam.hpp"

namespace mbot::slam {
settings::Fields slam_fields(SlamOptions& o);
}  // namespace mbot::slam
