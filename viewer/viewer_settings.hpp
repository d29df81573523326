// The viewer's settings ([viewer] in config/viewer/*.toml; `./mbot config show viewer`).
#pragma once

#include <string>

#include "common/settings.hpp"

namespace mbot::viewer {

struct ViewerOptions {
  int port = 8765;
  /// Serve every network interface (not only this computer): a token is then required.
  bool listen_all = false;
  std::string token;               ///< "" with listen_all: a random one, printed at the start
  std::string web_root;            ///< the page's files ("" = viewer/web of the source tree)
  double map_period_s = 0.5;       ///< the map's changes go out at most this often
  double channels_period_s = 0.5;  ///< the channel table
  double image_period_s = 0.5;     ///< camera frames (bus time)
  double max_drive_v = 0.3;        ///< m/s: keyboard driving from a page
  double max_drive_w = 1.5;        ///< rad/s
};

settings::Fields viewer_fields(ViewerOptions& o);

}  // namespace mbot::viewer
