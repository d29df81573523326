// SLAM mode names, in their own object file: a process that only names modes (the viewer's
// SLAM_MODE action) does not link the whole pipeline and its pose graph (Ceres).
#include <stdexcept>

#include "common/enum_names.hpp"
#include "slam/slam.hpp"

namespace mbot::slam {

namespace {
constexpr EnumName<Mode> kModeNames[] = {
    {Mode::kFull, "full"}, {Mode::kMapping, "mapping"}, {Mode::kLocalization, "localization"}};
}  // namespace

const char* mode_name(Mode m) { return name_of(m, kModeNames); }

Mode parse_mode(const std::string& s) {
  if (const auto m = value_of(s, kModeNames)) return *m;
  throw std::invalid_argument("unknown SLAM mode '" + s + "' (mapping, localization or full)");
}

std::vector<std::string> mode_names() { return names_of(kModeNames); }

}  // namespace mbot::slam
