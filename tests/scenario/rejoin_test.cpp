// A controller joining a run under way (estimator.first_slot > 0): the
// factory gives it an uninformative prior and holds the vehicle (zero
// sequences of the horizon's length, status "held") until EstimateTrust
// trusts the estimate, then it plans; a controller from slot 0 holds only
// until its first reading, which tells it the obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/beacon_model.hpp"
#include "controller/controller_station.hpp"
#include "controller/estimation/estimate_trust.hpp"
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
  // 0.0404 m^2 in all per reading, so the trace falls under 0.05^2 after
  // 0.0404 / 0.0025 = 16.2, i.e. 17 readings (more than the 5 of
  // min_fused_readings): 16 held slots, planned at the 17th.
  EXPECT_EQ(heldSlots(*controller, 300, Pose{5.0 * std::cos(2.0), 5.0 * std::sin(2.0), 2.0},
                      config.controller.mpc.problem.horizon_slots),
            16);
}

TEST(Rejoin, TheReadingsCountCanBeTheLastCondition) {
  ScenarioConfig config = loadScenario(kCircle, {"controller.rejoin.max_position_std_m=1"});
  config.controller.estimator.first_slot = 50;
  const auto controller = makeController(config);
  // The first reading already meets 1 m; the 5 of min_fused_readings decide.
  EXPECT_EQ(heldSlots(*controller, 50, Pose{5.0, 0.0, 1.5}, config.controller.mpc.problem.horizon_slots), 4);
}

/// As heldSlots, through a ControllerStation, with the S->C link's
/// reordering: the reading of every other slot is late and arrives with the
/// next one's, so only every other slot has a fresh reading; `late_too`
/// delivers the late one (fused as an older reading), or else loses it.
int heldSlotsReordered(ScenarioConfig config, bool late_too, const Pose& truth) {
  const Slot first = 301;
  config.controller.estimator.first_slot = first;
  ControllerStation station(makeController(config));
  for (int i = 0; i < 200; ++i) {
    const Slot k = first + i;
    std::vector<SensorReading> delivered;
    for (Slot generated = k - 1; i % 2 == 1 && generated <= k; ++generated) {
      if (generated == k - 1 && !late_too) continue;
      SensorReading reading;
      reading.generation_slot = generated;
      reading.measurement = beaconRangeBearing(truth);
      delivered.push_back(reading);
    }
    if (station.onSlot(k, delivered).decision.status != kHeldStatusName) return i;
  }
  return -1;
}

TEST(Rejoin, LateReadingsFusedOutOfOrderShortenTheHold) {
  const ScenarioConfig config = loadScenario(kCircle);
  const Pose truth{5.0 * std::cos(2.0), 5.0 * std::sin(2.0), 2.0};
  // Fresh readings at slots 1, 3, 5, ...: the 17th of them (see above) at
  // i = 33. With the late ones too, two readings at each of those slots:
  // 18 >= 17 at i = 17, with 9 fresh ones (>= 5).
  EXPECT_EQ(heldSlotsReordered(config, false, truth), 33);
  EXPECT_EQ(heldSlotsReordered(config, true, truth), 17);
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
