// When a controller that joins a run under way (a restart) may steer.
//
// Such a controller does not see where the vehicle went while it was away;
// steering from a stale prior drives the vehicle blind (measured: 2.4 m and
// 63 degrees off, into an obstacle). So it starts from its predecessor's
// filter carried forward along the plan the vehicle went on applying
// (RejoinOptions::informed_prior, rejoin_prior.hpp) when that is known, or
// else from an uninformative prior (RejoinOptions: at the beacon, with a
// huge standard deviation, which makes the EKF fuse the first reading as a
// linear position fix, free of linearisation error), keeps the vehicle
// stopped, and only steers once the estimate is trustworthy:
//
//   at least min_fused_readings readings fused since it joined
//   (informed_min_fused_readings from an informed prior), and
//   sqrt(trace of the position covariance) <= max_position_std_m.
//
// While stopped the believed input is exactly the applied one (zero), so the
// position converges as readings come in (about 16 readings of the default
// noise for 5 cm). The beacon does not observe the heading, so it cannot
// converge while the vehicle stands still: the prior's heading is the last
// one the controller's previous incarnation estimated when that is known
// (RejoinOptions::last_heading_rad), and the EKF refines it from the motion
// once the vehicle moves again.
//
// Plain value class; no clock, no I/O.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "common/angles.hpp"
#include "controller/estimation/rejoin_prior.hpp"

namespace ugv {

struct EstimateTrustOptions {
  /// Readings fused (range and bearing, range only or position fix) before
  /// the estimate may be trusted; >= 1. Default 20: 0.2 s of readings at
  /// Ts = 10 ms without losses, enough for the position bound below with the
  /// paper's sensor noise.
  int min_fused_readings = 20;
  /// Bound on sqrt(P_xx + P_yy), metres; > 0. Default 0.05 m, a quarter of
  /// the margin between the safety radius and the body (0.54 - 0.34 m).
  double max_position_std_m = 0.05;
};

struct RejoinOptions {
  EstimateTrustOptions trust;
  /// The predecessor's filter carried forward to the slot this controller
  /// joins (rejoin_prior.hpp), when its checkpoint is at hand: the prior
  /// then, held under informed_trust instead of trust. It takes precedence
  /// over position_std_m and last_heading_rad, which a reading contradicting
  /// it falls back on.
  std::optional<InformedPrior> informed_prior;
  /// trust.min_fused_readings for an informed prior, whose position is known
  /// already: a few readings to confirm it (the position bound stays
  /// trust's); >= 1. Default 5.
  int informed_min_fused_readings = 5;
  /// Standard deviation of the rejoining controller's prior position, at
  /// the beacon, metres; > 0. Default 100 m: uninformative on any arena.
  double position_std_m = 100.0;
  /// The heading the controller's previous incarnation last estimated, if
  /// it is known (its part in the same folder); the prior's heading then,
  /// with standard deviation heading_std_rad. Without it the prior heading
  /// is the scenario's initial one with standard deviation pi: the vehicle
  /// resumes blind in heading.
  std::optional<double> last_heading_rad;
  /// Standard deviation of a known prior heading, radians; > 0. Default 30
  /// degrees: the vehicle's turn on the plan it kept applying after the
  /// controller died, at the reference's turn rates.
  double heading_std_rad = kPi / 6.0;
};

/// status / status_code of a decision that held the vehicle (stop sequence)
/// because the estimate was not trusted yet.
inline constexpr const char* kHeldStatusName = "held";
inline constexpr int kHeldStatusCode = 100;

class EstimateTrust {
 public:
  /// Throws std::invalid_argument for options outside their ranges.
  explicit EstimateTrust(const EstimateTrustOptions& options);

  /// After the estimator's update of a slot: `fused` if a reading was fused
  /// in it, `covariance` the estimate's. Returns trusted(); once trusted,
  /// always trusted (a later bad stretch is the EKF's business).
  bool observe(bool fused, const Eigen::Matrix3d& covariance);
  bool trusted() const { return trusted_; }
  long fusedReadings() const { return fused_; }

 private:
  EstimateTrustOptions options_;
  long fused_ = 0;
  bool trusted_ = false;
};

}  // namespace ugv
