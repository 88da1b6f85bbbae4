// A controller joining a run under way (estimator.first_slot > 0): the
// factory gives it an uninformative prior and holds the vehicle (zero
// sequences of the horizon's length, status "held") until EstimateTrust
// trusts the estimate, then it plans (from its predecessor's plan carried
// forward, after a few readings, unless they contradict it); a controller
// from slot 0 holds only until its first reading, which tells it the
// obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/beacon_model.hpp"
#include "controller/estimation/estimate_trust.hpp"
#include "controller/mpc/mpc_controller.hpp"
#include "scenario/controller_factory.hpp"
#include "scenario/scenario_config.hpp"

namespace ugv {
namespace {

const std::string kCircle = std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/circle.yaml";

/// Steps `controller` from slot `first` with an exact reading of a vehicle
/// standing at `truth` every slot; the number of held decisions before the
/// first planned one (-1 if it never plans within `limit` slots).
int heldSlots(Controller& controller, Slot first, const Pose& truth, int horizon, int limit = 200) {
  for (int i = 0; i < limit; ++i) {
    SensorReading reading;
    reading.generation_slot = first + i;
    reading.measurement = beaconRangeBearing(truth);
    const ControlDecision decision = controller.step(first + i, &reading);
    if (decision.status != kHeldStatusName) return i;
    EXPECT_EQ(decision.status_code, kHeldStatusCode);
    EXPECT_EQ(decision.sequence.inputs.size(), static_cast<std::size_t>(horizon));
    for (const Input& u : decision.sequence.inputs) EXPECT_TRUE(u.v == 0.0 && u.omega == 0.0);
  }
  return -1;
}

TEST(Rejoin, HoldsUntilTheEstimateIsTrustedThenPlans) {
  ScenarioConfig config = loadScenario(kCircle);
  config.controller.estimator.first_slot = 300;
  config.controller.rejoin.last_heading_rad = 2.0;
  const auto controller = makeController(config);
  // Readings at r = 5 m: variances 0.1^2 along and (5 * 0.0349)^2 across,
  // about 0.04 m^2 in all per reading, so the trace falls under 0.05^2 after
  // 17 readings; the 20 readings of min_fused_readings decide: 19 held
  // slots, planned at the 20th.
  EXPECT_EQ(heldSlots(*controller, 300, Pose{5.0 * std::cos(2.0), 5.0 * std::sin(2.0), 2.0},
                      config.controller.mpc.problem.horizon_slots),
            19);
}

TEST(Rejoin, TheCovarianceBoundCanBeTheLastCondition) {
  ScenarioConfig config = loadScenario(kCircle, {"controller.rejoin.min_fused_readings=1",
                                                 "controller.rejoin.max_position_std_m=0.1"});
  config.controller.estimator.first_slot = 50;
  const auto controller = makeController(config);
  // 0.04 / n <= 0.01 from n = 5 on (the first reading, a position fix at
  // range 5.2 m, a little above 0.04): 4 held slots.
  EXPECT_EQ(heldSlots(*controller, 50, Pose{5.0, 0.0, 1.5}, config.controller.mpc.problem.horizon_slots), 4);
}

TEST(Rejoin, APriorFromThePredecessorsPlanIsTrustedAfterAFewReadings) {
  ScenarioConfig config = loadScenario(kCircle);
  config.controller.estimator.first_slot = 300;
  const Pose truth{5.0 * std::cos(2.0), 5.0 * std::sin(2.0), 2.0};
  config.controller.rejoin.informed_prior = InformedPrior{truth, {0.03, 0.03, 0.02}};
  const auto controller = makeController(config);
  // The prior is inside the position bound already (0.03^2 * 2 < 0.05^2):
  // informed_min_fused_readings (5) decide, planned at the 5th reading.
  EXPECT_EQ(heldSlots(*controller, 300, truth, config.controller.mpc.problem.horizon_slots), 4);
  EXPECT_FALSE(dynamic_cast<const MpcController&>(*controller).informedPriorDiscarded());
}

TEST(Rejoin, APriorTheReadingsContradictIsDiscardedForTheUninformativeOne) {
  ScenarioConfig config = loadScenario(kCircle);
  config.controller.estimator.first_slot = 300;
  config.controller.rejoin.last_heading_rad = 2.0;
  const Pose truth{5.0 * std::cos(2.0), 5.0 * std::sin(2.0), 2.0};
  // A metre off, 3 cm sure of itself: the gate (0.999, chi-square 13.8 for 2
  // dof) rejects the first reading, whose innovation is 0.41 m along the ray
  // (sigma 0.1) and 0.91 m across it (sigma 0.17), squared and scaled 44.
  config.controller.rejoin.informed_prior = InformedPrior{Pose{truth.x + 1.0, truth.y, 2.0}, {0.03, 0.03, 0.02}};
  const auto controller = makeController(config);
  // The filter starts again at slot 300 from the beacon and fuses that
  // reading as its first: from there as HoldsUntilTheEstimateIsTrustedThenPlans.
  EXPECT_EQ(heldSlots(*controller, 300, truth, config.controller.mpc.problem.horizon_slots), 19);
  const auto& mpc = dynamic_cast<const MpcController&>(*controller);
  EXPECT_TRUE(mpc.informedPriorDiscarded());
  // On the truth from the exact readings, but for the slot of the first
  // plan (predicted at up to 1 m/s).
  EXPECT_LT(std::hypot(mpc.estimator().estimate().x - truth.x, mpc.estimator().estimate().y - truth.y), 0.0101);
}

TEST(Rejoin, AControllerFromSlotZeroHoldsOnlyUntilItsFirstReading) {
  const ScenarioConfig config = loadScenario(kCircle);
  const auto controller = makeController(config);
  // No reading at slots 0-2 (delayed or lost): nothing known of the
  // obstacles, so stop sequences; the reading at slot 3 ends the hold.
  for (Slot k = 0; k < 3; ++k) {
    const ControlDecision decision = controller->step(k, nullptr);
    EXPECT_EQ(decision.status, kHeldStatusName) << k;
    for (const Input& u : decision.sequence.inputs) EXPECT_TRUE(u.v == 0.0 && u.omega == 0.0);
  }
  EXPECT_EQ(heldSlots(*controller, 3, Pose{5.0, 0.0, 1.5}, config.controller.mpc.problem.horizon_slots), 0);
  // Once planning, a slot without a reading plans on the prediction.
  EXPECT_NE(controller->step(4, nullptr).status, kHeldStatusName);
}

}  // namespace
}  // namespace ugv
