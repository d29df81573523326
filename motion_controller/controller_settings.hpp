// The [controller] settings table (FollowerOptions). Profiles: config/controller/*.toml.
#pragma once

#include "common/settings.hpp"
#include "motion_controller/path_follower.hpp"

namespace mbot::control {
settings::Fields controller_fields(FollowerOptions& o);
}  // namespace mbot::control
