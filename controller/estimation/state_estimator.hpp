// The controller's state estimate under delayed measurements: the paper's
// Compensator feeding the EKF (Algorithm 1, lines "Estimate z_{k|k-tau}" and
// "Feed z_{k|k-tau} into the EKF"), plus two alternatives for comparison.
//
// Timing per controller slot k (the estimator's slot()):
//   (a) the filter already holds the prior for s_k;
//   (b) if the smart receiver produced a NEW fresher measurement z_j (j <= k),
//       call fuseMeasurement(z_j, j, k);
//   (c) read estimate() as s_hat_k and solve the MPC;
//   (d) call commitPlan(k, U*_k): the plan is buffered, U*_k[0] is taken as
//       the input believed applied during slot k (or, with
//       actuation_lag_probabilities, the mean of what the actuator may apply
//       from the plans it may hold), and the filter predicts to k + 1.
// The estimator starts at slot 0 with the prior EkfOptions::initial_pose.
//
// Compensation modes, for a measurement z_j fused at slot k >= j:
//   kNone   z_j is fused at slot k as if it were z_k (the stale baseline).
//   kPaper  the paper's Compensator: s~_j = (r cos a, r sin a, theta_hat_j),
//           with theta_hat_j the estimate this estimator reported for slot j;
//           s~ is rolled forward k - j Euler steps with the buffered plan
//           U*_j (elements 0 .. k-j-1; the believed inputs where U*_j is
//           missing or too short); z_{k|j} = h(s~_k) is fused at slot k
//           (for j = k, z_k itself). A reading with a negative range (noise
//           near the beacon) inverts to the point mirrored through the
//           beacon; its z_{k|j} keeps a negative range, (-r, alpha + pi), so
//           that its bearing stays on the measured ray instead of turning by
//           pi.
//           Its noise is still modelled as R although the roll-forward adds
//           heading and input error to it.
//   kReplay a second filter stays anchored at the slot of the last fused
//           measurement. On z_j it is predicted from its slot to j with the
//           believed inputs, updated with z_j at slot j, and the current
//           filter becomes a copy of it predicted from j to k. Each
//           measurement is thus fused once, at the time it describes, with
//           the covariance the filter had then, and the k - j prediction steps
//           after it add process noise as they should; with exactly known
//           inputs the result equals a filter that received z_j on time.
//
// Every measurement is fused at most once, in every mode; the estimator
// itself refuses one not fresher than the last fused (kNotFresher), or, with
// fuse_older_readings (kPaper), one whose slot it fused before (kAlreadyFused). A literal
// reading of Algorithm 1 would re-feed the same stale z every slot until a
// fresher one arrives; that counts its noise once per slot, drives the
// covariance down without new information and makes the filter overconfident.
//
// Buffers (believed inputs, reported headings, plans) hold the last
// history_slots slots. A measurement older than that returns kTooOld and is
// not fused; in kReplay the anchor is advanced (prediction only, which is
// what it would do anyway) as its slot leaves the history.
//
// Value semantics: owns its filters and buffers; copyable. No clock, no I/O,
// no randomness.
#pragma once

#include <deque>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/types.hpp"
#include "controller/estimation/ekf.hpp"

namespace ugv {

enum class CompensationMode { kPaper, kNone, kReplay };

/// "paper", "none" or "replay"; empty for anything else.
std::optional<CompensationMode> parseCompensationMode(std::string_view name);
/// The name parseCompensationMode accepts.
std::string_view toString(CompensationMode mode);

struct StateEstimatorOptions {
  /// The filter; its initial_pose is the prior for slot 0.
  EkfOptions ekf;
  /// How delayed measurements are used; see the file comment.
  CompensationMode compensation = CompensationMode::kPaper;
  /// Slots of history kept (2.56 s at 10 ms); must be >= 1. Measurements older
  /// than this many slots are refused with kTooOld.
  int history_slots = 256;
  /// The first slot: 0, or the slot at which a restarted controller joins a
  /// real-time run under way (slots are consecutive from it).
  Slot first_slot = 0;
  /// kPaper only: also fuse a measurement older than the last fused one if
  /// it was never fused before (kAlreadyFused otherwise). The paper's smart
  /// receiver drops such a reading; with S->C delays of up to 5 slots that
  /// is a third to a half of the readings, each with noise independent of
  /// the rest. It is fused at its own slot, from the filter as it was then,
  /// and the slots since are re-run (their inputs and fusions as recorded):
  /// an out-of-sequence update. Compensating it instead, as the freshest
  /// one is, made the filter overconfident (the roll-forward with the
  /// filter's own heading cancels the heading's part of the innovation).
  /// kNone and kReplay keep the freshest-only rule (kNone fuses a reading as
  /// if it were current, so an older one would be staler still; kReplay's
  /// anchor cannot go back before the last fused slot).
  bool fuse_older_readings = true;
  /// w_j: the probability that the actuator applies, in slot k, the plan
  /// committed at slot k - j (expected_input.hpp). Empty: the plan of slot k
  /// itself is believed applied, exactly (the paper). Otherwise the believed
  /// input is the mean of U*_{k-j}[j] under w (a stop where a plan is
  /// missing or has run out) and their spread is added as input noise.
  /// Non-negative, summing to 1. The scenario loader derives them from the
  /// C->A link (controller.expected_actuation).
  std::vector<double> actuation_lag_probabilities;
};

/// What fuseMeasurement did with a measurement.
enum class FuseStatus {
  kApplied,     ///< handed to the EKF; FuseResult::update has its verdict
  kTooOld,      ///< generated before the history; not fused
  kNotFresher,  ///< not newer than the last fused measurement; not fused
  kAlreadyFused, ///< fuse_older_readings: this slot's measurement was fused before
  kFromFuture,  ///< measured_at > now; not fused
  kWrongSlot    ///< now != slot(); not fused
};

struct FuseResult {
  FuseStatus status = FuseStatus::kWrongSlot;
  /// The EKF's verdict; set exactly when status == kApplied.
  std::optional<UpdateStatus> update;
  /// The measurement handed to the EKF: z_j in kNone and kReplay, the
  /// compensated z_{k|j} in kPaper. Meaningful only when kApplied.
  RangeBearing fused_measurement;
};

/// What commitPlan did with a plan.
enum class PlanStatus {
  kCommitted,        ///< buffered; inputs[0] believed applied; predicted to k+1
  kRejectedInvalid,  ///< empty or non-finite: not buffered, but the slot still
                     ///< advances, believing the actuator continues the last
                     ///< committed plan (zero once it is exhausted)
  kWrongSlot         ///< k != slot() or plan.generation_slot != k; nothing done
};

/// How often each outcome occurred since construction.
struct StateEstimatorCounters {
  long fused = 0;                ///< kApplied with UpdateStatus::kFused
  long range_only = 0;           ///< kApplied with UpdateStatus::kRangeOnly
  long position_fix = 0;         ///< kApplied with UpdateStatus::kPositionFix
  long rejected_non_finite = 0;  ///< kApplied with UpdateStatus::kRejectedNonFinite
  long rejected_outlier = 0;     ///< kApplied with UpdateStatus::kRejectedOutlier
  long too_old = 0;
  long not_fresher = 0;
  long already_fused = 0;
  long from_future = 0;
  long wrong_slot = 0;  ///< from either fuseMeasurement or commitPlan
  long plans_committed = 0;
  long plans_rejected = 0;
};

class StateEstimator {
 public:
  /// Throws std::invalid_argument for invalid EKF options or history_slots < 1.
  explicit StateEstimator(const StateEstimatorOptions& options);

  /// Step (b): fuse measurement z generated at slot `measured_at`, at the
  /// current slot `now` (must equal slot()).
  FuseResult fuseMeasurement(const RangeBearing& z, Slot measured_at, Slot now);

  /// Step (d): commit the plan U*_k solved at slot k (must equal slot()) and
  /// predict the filter to slot k + 1.
  PlanStatus commitPlan(Slot k, const ControlSequence& plan);

  /// s_hat at slot(): the prior, or the posterior once a measurement is fused.
  const Pose& estimate() const { return filter_.estimate(); }
  const Eigen::Matrix3d& covariance() const { return filter_.covariance(); }

  /// Whether a measurement older than the last fused one is fused
  /// (StateEstimatorOptions::fuse_older_readings, in kPaper only).
  bool fusesOlderMeasurements() const;

  /// The slot k whose state estimate() describes.
  Slot slot() const { return slot_; }
  const StateEstimatorCounters& counters() const { return counters_; }

 private:
  // What the estimator knew about one past slot.
  struct SlotRecord {
    Input believed_input;     // input assumed applied during the slot
    Eigen::Vector2d believed_input_variance = Eigen::Vector2d::Zero();  // its spread (expected_input.hpp)
    double reported_heading;  // estimate().theta when the plan was committed
    std::vector<Input> plan;  // U* committed at the slot; empty if rejected
    // fuse_older_readings only: the filter at the start of the slot and the
    // measurements fused in it (as handed to the EKF), so that a reading of
    // the slot arriving later can be fused there and the slots since re-run.
    std::optional<Ekf> prior;
    std::vector<RangeBearing> fused;
  };

  Slot oldestRecordedSlot() const { return slot_ - static_cast<Slot>(history_.size()); }
  const SlotRecord& record(Slot s) const;
  SlotRecord& record(Slot s);
  UpdateStatus fuseAtItsSlot(const RangeBearing& z, Slot measured_at);
  Input believedInputWithoutPlan(Slot k) const;
  /// The record of slot k (now slot_) for `plan`, committed or not: its
  /// believed input, and with actuation_lag_probabilities their mean over
  /// the plans the actuator may hold.
  SlotRecord believedRecord(Slot k, const ControlSequence& plan, bool valid) const;
  RangeBearing compensate(const RangeBearing& z, Slot measured_at) const;
  UpdateStatus replay(const RangeBearing& z, Slot measured_at);
  void predictOver(Ekf* filter, Slot from, Slot to) const;
  void countUpdate(UpdateStatus status);

  StateEstimatorOptions options_;
  Ekf filter_;                 // the current estimate, at slot_
  std::optional<Ekf> anchor_;  // kReplay only: filter at anchor_slot_
  Slot anchor_slot_ = 0;
  std::optional<Slot> last_fused_;
  std::set<Slot> fused_slots_;      // fuse_older_readings: slots fused, within the history
  std::optional<Ekf> current_prior_;         // fuse_older_readings: the filter at the start of slot_
  std::vector<RangeBearing> current_fused_;  // fuse_older_readings: fused in slot_ so far
  ControlSequence last_plan_;       // last committed plan; empty inputs before one
  std::deque<SlotRecord> history_;  // slots [oldestRecordedSlot(), slot_)
  Slot slot_ = 0;
  StateEstimatorCounters counters_;
};

}  // namespace ugv
