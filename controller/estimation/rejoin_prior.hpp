// Where a restarted controller starts its filter: from what its
// predecessor last sent.
//
// A controller killed at slot j leaves the vehicle to the actuator, which
// goes on applying the last plan it received, U*_j (or one a slot or two
// older, nearly the same), element by element, and stops once it has run
// out (actuator/). So the vehicle's state when the next incarnation joins at
// slot k0 is, but for the input disturbances, where U*_j takes the
// estimate of slot j. Each slot the real-time controller writes that
// estimate, its covariance and the plan it sent (a PlanCheckpoint) to one
// file beside its part; the next incarnation carries that filter forward
// open loop to k0 with the EKF's own prediction (its process noise grows
// the covariance for every slot of the gap) and starts from there, instead
// of from a prior that knows nothing (estimate_trust.hpp). So a few
// readings confirm its position (RejoinOptions::informed_min_fused_readings)
// where an uninformative prior needs twenty, and it starts with the heading
// the vehicle has, not the one it had at the kill.
//
// The prior is only as good as the assumption that the vehicle followed
// the plan; a reading that contradicts it discards it (RejoinHold::fallback
// in mpc_controller.hpp).
//
// Plain functions; no clock, no I/O.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/types.hpp"
#include "controller/estimation/ekf.hpp"

namespace ugv {

/// What a controller decided and sent at one slot, as its next incarnation
/// needs it.
struct PlanCheckpoint {
  std::uint64_t run_id = 0;            ///< the run it belongs to (another run's is not used)
  Slot slot = 0;                       ///< the slot of the decision
  Pose estimate;                       ///< the estimate it used (s_hat of that slot)
  std::array<double, 9> covariance{};  ///< that estimate's covariance over (x, y, theta), row-major
  std::vector<Input> plan;             ///< U* as sent, element 0 applied in `slot`
};

/// One line of text; parsePlanCheckpoint reads it back exactly (17
/// significant digits).
std::string formatPlanCheckpoint(const PlanCheckpoint& checkpoint);
/// nullopt unless `text` is a whole formatPlanCheckpoint line (a file cut
/// short, garbage, a non-finite value or a negative variance).
std::optional<PlanCheckpoint> parsePlanCheckpoint(const std::string& text);

struct InformedPrior {
  Pose pose;
  std::array<double, 3> std{};  ///< standard deviations of (x [m], y [m], theta [rad])
};

/// The checkpoint's filter predicted from its slot to `join_slot`: one EKF
/// prediction per slot with the plan's element of that slot, a stop once
/// the plan has run out. The correlations of the checkpoint's covariance
/// are left out (the prediction starts from its diagonal). nullopt if
/// `join_slot` is not after the checkpoint's slot or the result is not
/// finite.
std::optional<InformedPrior> carryForward(const PlanCheckpoint& checkpoint, Slot join_slot, const EkfOptions& ekf);

}  // namespace ugv
