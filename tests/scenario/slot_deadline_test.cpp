// The real-time controller's slot deadline (Controller::setSlotDeadline)
// reaches the plan of both MPC methods: one already passed cuts the plan
// short, and says so; none (lock-step) leaves the deterministic solve.
#include <gtest/gtest.h>

#include <string>

#include "common/beacon_model.hpp"
#include "scenario/controller_factory.hpp"
#include "scenario/scenario_config.hpp"

namespace ugv {
namespace {

const std::string kCircle = std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/circle.yaml";

class SlotDeadline : public ::testing::TestWithParam<const char*> {};

TEST_P(SlotDeadline, OnePassedCutsThePlanShortAndNoneLeavesTheSolve) {
  const ScenarioConfig config = loadScenario(kCircle, {std::string("controller.algorithm=") + GetParam()});
  const auto capped = makeController(config);
  const auto free_running = makeController(config);
  // An exact reading of the vehicle at the circle's start, every slot.
  const auto decide = [](Controller& controller, Slot k, const Deadline& deadline) {
    SensorReading reading;
    reading.generation_slot = k;
    reading.measurement = beaconRangeBearing(Pose{5.0, 0.0, 1.5707963267948966});
    controller.setSlotDeadline(deadline);
    return controller.step(k, &reading);
  };
  for (Slot k = 0; k < 3; ++k) {
    const ControlDecision cut = decide(*capped, k, Deadline::within(-1.0));
    const ControlDecision solved = decide(*free_running, k, Deadline());
    EXPECT_TRUE(cut.time_capped) << "slot " << k;
    EXPECT_EQ(cut.iterations, 0) << "slot " << k;
    EXPECT_FALSE(solved.time_capped) << "slot " << k;
    EXPECT_GT(solved.iterations, 0) << "slot " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(BothMpcMethods, SlotDeadline, ::testing::Values("mpc", "mpc_basic"));

}  // namespace
}  // namespace ugv
