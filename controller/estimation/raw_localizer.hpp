// The baselines' localisation: no filter, only the raw beacon reading and the
// controller's own commands. This is what "no measurement-noise mitigation"
// means for PID, LQR and the uncompensated MPC in the paper's Table
// "comparetable4methods"; the paper's own scheme uses state_estimator.hpp.
//
// Position: the freshest reading inverted, x = r cos(alpha), y = r sin(alpha)
// (poseFromRangeBearing), with all of its noise.
// Heading: the beacon does not observe it, so it is dead-reckoned from the
// initial heading with the yaw rate the controller commanded each slot,
// theta_{k+1} = theta_k + ts * omega_k. It drifts with the plant's yaw-rate
// disturbance and with every slot in which the actuator applied something
// else (C-A losses and delays); nothing corrects it. Differencing successive
// raw positions instead would give a heading buried in the sensor noise
// (0.1 m range noise against 1 cm of travel per slot at 1 m/s).
//
// What a delayed or missing reading does depends on StaleHandling:
//   kAsCurrent  a reading z_j fused at slot k >= j is taken as the position at
//               k, and held unchanged through the slots without a fresh one
//               (no delay or loss compensation: MPC [mao2020robust], PID).
//   kPredict    the predictive compensator of [nguyen2015packet]: z_j is
//               inverted at slot j with the dead-reckoned heading of slot j and
//               rolled forward to k with the commands sent in slots j .. k-1;
//               in a slot without a fresh reading the pose is predicted one
//               step with the command of the previous slot (LQR).
// The heading is the same in both modes: rolling forward from slot j with the
// commanded yaw rates reproduces the dead-reckoned heading exactly.
//
// Timing per slot k, as for StateEstimator: fuse(z_j, j, k) if a fresh reading
// arrived, read pose(), then commit(k, u_k) with the input sent for slot k,
// which advances to k + 1. Before the first reading the position is the
// initial pose's (the same prior the EKF is given).
//
// Value semantics: copyable; no clock, no I/O, no randomness.
#pragma once

#include <deque>

#include "common/types.hpp"

namespace ugv {

enum class StaleHandling { kAsCurrent, kPredict };

struct RawLocalizerOptions {
  /// Sampling time, seconds; must be > 0.
  double ts_s = 0.01;
  /// Position used before the first reading, and the initial heading.
  Pose initial_pose;
  StaleHandling stale = StaleHandling::kAsCurrent;
  /// kPredict only: slots of commands kept for rolling readings forward; a
  /// reading older than this is refused with kTooOld. Must be >= 1. 256
  /// slots (2.56 s) is far beyond the links' maximum delay.
  int history_slots = 256;
};

enum class LocalizeStatus {
  kApplied,     ///< done: the reading defines the position (fuse), or the
                ///< slot advanced (commit)
  kTooOld,      ///< kPredict: generated before the command history; ignored
  kFromFuture,  ///< measured_at > now; ignored
  kWrongSlot    ///< now (or k of commit) != slot(); nothing done
};

class RawLocalizer {
 public:
  /// Throws std::invalid_argument when ts_s <= 0 or history_slots < 1.
  explicit RawLocalizer(const RawLocalizerOptions& options);

  /// Takes reading z, generated at slot `measured_at`, at the current slot `now`.
  LocalizeStatus fuse(const RangeBearing& z, Slot measured_at, Slot now);

  /// Records the input sent for slot k (= slot()) and advances to k + 1.
  LocalizeStatus commit(Slot k, const Input& commanded);

  /// The pose at slot(). The heading is continuous (not wrapped), like
  /// stepUnicycle's, so its history has no jumps.
  const Pose& pose() const { return pose_; }
  Slot slot() const { return slot_; }

 private:
  struct SlotRecord {
    double heading;  // dead-reckoned heading at the slot
    Input command;   // input sent for the slot
  };

  RawLocalizerOptions options_;
  Pose pose_;
  std::deque<SlotRecord> history_;  // kPredict: slots [slot_ - size, slot_)
  Slot slot_ = 0;
};

}  // namespace ugv
