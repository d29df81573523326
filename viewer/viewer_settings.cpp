#include "viewer/viewer_settings.hpp"

namespace mbot::viewer {

settings::Fields viewer_fields(ViewerOptions& o) {
  settings::Fields f;
  f.num("port", o.port, "--port", "the page's TCP port", 1, 65535)
      .flag("listen_all", o.listen_all, "--listen-all",
            "serve every network interface (a token is then required; default: this computer only)")
      .text("token", o.token, "--token", "the token pages must give (?token=...)")
      .text("web_root", o.web_root, "--web-root", "the page's files (default: viewer/web)")
      .num("map_period_s", o.map_period_s, "", "s between the map's changes", 0.05, 60)
      .num("channels_period_s", o.channels_period_s, "", "s between channel tables", 0.05, 60)
      .num("image_period_s", o.image_period_s, "", "s between camera frames", 0.0, 60)
      .num("max_drive_v", o.max_drive_v, "", "m/s: keyboard driving limit", 0.0, 2.0)
      .num("max_drive_w", o.max_drive_w, "", "rad/s: keyboard driving limit", 0.0, 10.0);
  return f;
}

}  // namespace mbot::viewer
