// Monte Carlo localization (Thrun et al., Probabilistic Robotics, ch. 8):
//  - action model: the odometry motion as rotate-translate-rotate, each part perturbed by zero-mean
//    noise whose std grows with the motion (the BotLab report's k1, k2 form) plus small floors;
//  - sensor model: the likelihood field (default) or the report's end-cell model (0.5 occupied,
//    0.1 free, 0 beyond range) as an option;
//  - low-variance resampling, only when the effective sample size drops below a fraction of N;
//  - pose estimate: the weighted mean of the best particles (report: top 25%), angles averaged on
//    the circle;
//  - augmented MCL (w_slow / w_fast averages of the measurement likelihood) injects random
//    particles over the free space when the likelihood collapses (kidnapped robot), and the filter
//    can start globally with particles spread over the free space.
// Randomness comes from the generator passed in.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "slam/likelihood_field.hpp"
#include "slam/scan.hpp"

namespace mbot::slam {

enum class SensorModel { kLikelihoodField, kEndCell };

struct PfOptions {
  int particles = 300;
  /// Global localization without the global search (slam/global_search.hpp; no beam hit a
  /// wall): this many random hypotheses are weighed on the first scan, of which the first
  /// resampling keeps `particles` (the filter then runs at its usual size).
  int global_particles = 3000;
  double k1 = 0.05;  ///< rotation noise std per rad of rotation
  double k2 = 0.05;  ///< translation noise std per m of translation
  double min_trans_std = 0.002, min_rot_std = 0.002;  ///< floors per update (m, rad)
  double resample_ess = 0.5;                          ///< resample when ESS < this * N
  double top_fraction = 0.25;                         ///< estimate from the best particles
  SensorModel sensor = SensorModel::kLikelihoodField;
  double beam_correlation = 8.0;  ///< each beam's log-likelihood counts 1/beam_correlation
  double max_range = 5.0;         ///< beams at or beyond it are not scored
  int beam_stride = 1;            ///< score every k-th beam
  bool augmented = true;
  double alpha_slow = 0.001, alpha_fast = 0.1;
  void validate() const;
};

struct Particle {
  Pose2 pose;
  Pose2 parent;
  double weight = 0;
  /// Put anywhere on the map by augmented MCL's last resampling (not drawn from the filter's
  /// belief); a copy made by a later resampling is the belief's again.
  bool injected = false;
};

class ParticleFilter {
 public:
  explicit ParticleFilter(const PfOptions& o = {});
  void init_at(const Pose2& p, double spread_xy, double spread_theta, std::mt19937_64& rng);
  /// Spread over the free cells (log-odds < 0) of the map.
  void init_global(const OccupancyGrid& map, std::mt19937_64& rng);
  /// Action model for the odometry motion from `from` to `to`.
  void predict(const Pose2& from, const Pose2& to, std::mt19937_64& rng);
  /// Proposal from a scan match: particles drawn from N(center, cov).
  void propose_around(const Pose2& center, const Eigen::Matrix3d& cov, std::mt19937_64& rng);
  /// Weights from the scan (beam points in the robot frame). Returns the mean per-beam likelihood.
  double weigh(const std::vector<BeamPoint>& beams, const LikelihoodField& field,
               const OccupancyGrid* grid);
  /// Low-variance resampling when the ESS is low; augmented MCL injection if enabled and a map is
  /// given.
  bool resample(std::mt19937_64& rng, const OccupancyGrid* map_for_injection);
  Pose2 estimate() const;
  double ess() const;
  double spread() const;  ///< RMS distance of the particles from the estimate (m)
  /// The distance from `about` (the SLAM pose) within which `fraction` of the particles lie (m),
  /// the ones augmented MCL injected across the map at the last resampling left out: the
  /// filter's confidence. (Injection follows the likelihood's short average below its long one,
  /// which also happens while tracking well, from a corridor into a room; counted in, a quarter
  /// injected made a pose off by 0.02 m look lost by metres.) All injected: all counted.
  double core_spread(const Pose2& about, double fraction = 0.75) const;
  const std::vector<Particle>& particles() const { return p_; }
  std::vector<Particle>& particles() { return p_; }
  const PfOptions& options() const { return o_; }
  int injected_last() const { return injected_; }
  /// Augmented MCL's slow and fast averages of the measurement likelihood (0, 0: none yet). A
  /// restarted filter given the ones it had judges injection against the same history.
  struct Averages {
    double slow = 0, fast = 0;
  };
  Averages averages() const { return {w_slow_, w_fast_}; }
  /// Throws std::invalid_argument for a negative or non-finite average.
  void set_averages(const Averages& a);

 private:
  PfOptions o_;
  std::vector<Particle> p_;
  std::vector<double> logw_;
  std::vector<float> bx_, by_;  // scratch: beam endpoints
  double w_slow_ = 0, w_fast_ = 0;
  int injected_ = 0;
  std::vector<int> free_cells_;
  const OccupancyGrid* free_src_ = nullptr;
};

/// Circular weighted mean of angles.
double mean_angle(const std::vector<double>& a, const std::vector<double>& w);

}  // namespace mbot::slam
