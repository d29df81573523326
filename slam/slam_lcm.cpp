// LCM <-> SLAM conversions.
#include "slam/slam_lcm.hpp"

#include <algorithm>

namespace mbot::slam {

LaserScan from_lcm(const mbot_lcm_msgs::lidar_t& m) {
  LaserScan s;
  s.utime = m.utime;
  const size_t n =
      std::min({static_cast<size_t>(std::max(0, m.num_ranges)), m.ranges.size(), m.thetas.size()});
  s.ranges.assign(m.ranges.begin(), m.ranges.begin() + n);
  s.thetas.assign(m.thetas.begin(), m.thetas.begin() + n);
  if (m.times.size() >= n) {
    s.times.assign(m.times.begin(), m.times.begin() + n);
    // Logs whose per-beam times are missing or not increasing: treat the scan as instantaneous.
    for (size_t i = 1; i < n; ++i)
      if (s.times[i] < s.times[i - 1]) {
        s.times.clear();
        break;
      }
  }
  return s;
}

mbot_lcm_msgs::particles_t to_lcm(const std::vector<Particle>& p, int64_t utime,
                                  size_t max_particles) {
  mbot_lcm_msgs::particles_t m{};
  m.utime = utime;
  const size_t stride = std::max<size_t>(1, p.size() / max_particles);
  for (size_t i = 0; i < p.size(); i += stride) {
    mbot_lcm_msgs::particle_t q{};
    q.pose.utime = q.parent_pose.utime = utime;
    q.pose.x = static_cast<float>(p[i].pose.x), q.pose.y = static_cast<float>(p[i].pose.y);
    q.pose.theta = static_cast<float>(p[i].pose.theta);
    q.parent_pose.x = static_cast<float>(p[i].parent.x),
    q.parent_pose.y = static_cast<float>(p[i].parent.y);
    q.parent_pose.theta = static_cast<float>(p[i].parent.theta);
    q.weight = p[i].weight;
    m.particles.push_back(q);
  }
  m.num_particles = static_cast<int32_t>(m.particles.size());
  return m;
}

void add_slam_model_options(CLI::App& app, SlamOptions& o) {
  app.add_option("--resolution", o.resolution, "map resolution (m)");
  app.add_option("--hit", o.mapper.hit, "log-odds added at a beam's end");
  app.add_option("--miss", o.mapper.miss, "log-odds removed along a beam");
  app.add_option("--max-range", o.mapper.max_range, "maximum usable range (m)");
  app.add_option("--k1", o.pf.k1, "rotation noise per rad");
  app.add_option("--k2", o.pf.k2, "translation noise per m");
  app.add_option("--sigma", o.field.sigma, "likelihood field sigma (m)");
  app.add_option("--freeze-after-scans", o.freeze_after_scans,
                 "freeze the cells the first N scans observed well (0: never; anchors home)");
  app.add_option("--home-relocalize", o.home_relocalize_radius,
                 "m: within this of the start, also match against the frozen home map alone and "
                 "move onto it (needs --freeze-after-scans; 0: off)");
  app.add_option("--map-max-turn", o.map_max_turn,
                 "rad: scans turning more than this are not mapped (0: map every scan)");
  app.add_option("--proposal-inflation", o.proposal_inflation,
                 "scale of the scan match covariance the particles are drawn from");
  app.add_option("--prior-xy", o.matcher.prior_xy,
                 "scan matcher's motion prior: position std at no motion (m)");
  app.add_option("--prior-xy-per-m", o.matcher.prior_xy_per_m,
                 "scan matcher's motion prior: position std added per m driven");
  app.add_option("--prior-theta", o.matcher.prior_theta,
                 "scan matcher's motion prior: heading std at no motion (rad)");
  app.add_option("--prior-theta-per-rad", o.matcher.prior_theta_per_rad,
                 "scan matcher's motion prior: heading std added per rad turned");
}

}  // namespace mbot::slam
