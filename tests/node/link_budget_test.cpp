// The link budget: which paths a process can judge, what each needs, what
// the schedule leaves it (Ts = 10 ms: S->C 4 ms, C->A 2 ms, actuator to
// plant 1 ms).
#include <gtest/gtest.h>

#include "node/link_budget.hpp"

namespace ugv {
namespace {

TEST(LinkBudget, TheChannelJudgesBothLinksOfTheGroundStation) {
  // Vehicle / ground station: the sensor and the actuator 2.2 ms away, the
  // controller on the same host.
  const std::vector<PathBudget> budgets =
      linkBudget({Duty::kS2cLink, Duty::kC2aLink},
                 {{Duty::kSensor, 2.2}, {Duty::kController, 0.1}, {Duty::kActuator, 2.2}}, 0.01);
  ASSERT_EQ(budgets.size(), 2u);
  EXPECT_EQ(budgets[0].path, "sensor_to_controller");
  EXPECT_DOUBLE_EQ(budgets[0].need_ms, 2.3);
  EXPECT_NEAR(budgets[0].allowed_ms, 4.0, 1e-9);
  EXPECT_TRUE(budgets[0].fits());
  EXPECT_EQ(budgets[1].path, "controller_to_actuator");
  EXPECT_DOUBLE_EQ(budgets[1].need_ms, 2.3);
  EXPECT_NEAR(budgets[1].allowed_ms, 2.0, 1e-9);
  EXPECT_FALSE(budgets[1].fits());
}

TEST(LinkBudget, AnActuatorFarFromThePlantDoesNotFit) {
  // Four hosts: the plant's own hop crosses the network.
  const std::vector<PathBudget> budgets = linkBudget({Duty::kActuator}, {{Duty::kSensor, 2.1}, {Duty::kC2aLink, 2.1}}, 0.01);
  ASSERT_EQ(budgets.size(), 1u);  // C->A: the controller's hop is not the actuator's to measure
  EXPECT_EQ(budgets[0].path, "actuator_to_plant");
  EXPECT_NEAR(budgets[0].allowed_ms, 1.0, 1e-9);
  EXPECT_FALSE(budgets[0].fits());
}

TEST(LinkBudget, APathWithAnUnheardPeerIsNotJudged) {
  EXPECT_TRUE(linkBudget({Duty::kS2cLink, Duty::kC2aLink}, {{Duty::kSensor, 0.1}}, 0.01).empty());
}

}  // namespace
}  // namespace ugv
