#include "sensor/obstacle_field.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "common/angles.hpp"
#include "common/obstacle_motion.hpp"

namespace ugv {
namespace {

TEST(ObstacleField, StaticStaysAndMovingFollowsClosedForm) {
  const Obstacle still{1, 2.7, 1.7, 0.3, 0.0, 0.5};
  const Obstacle north{2, 1.0, 2.0, kPi / 2.0, 0.5, 0.15};
  const ObstacleField field({still, north}, 0.01);

  const std::vector<Obstacle> at1000 = field.at(1000);  // t = 10 s
  ASSERT_EQ(at1000.size(), 2u);
  EXPECT_EQ(at1000[0].id, 1);
  EXPECT_EQ(at1000[0].x, 2.7);
  EXPECT_EQ(at1000[0].y, 1.7);
  EXPECT_EQ(at1000[1].id, 2);
  EXPECT_NEAR(at1000[1].x, 1.0, 1e-12);
  EXPECT_NEAR(at1000[1].y, 2.0 + 0.5 * 10.0, 1e-12);
  EXPECT_EQ(at1000[1].radius, 0.15);
  EXPECT_EQ(at1000[1].heading, kPi / 2.0);
  EXPECT_EQ(field.at(0)[1].y, 2.0);
}

TEST(ObstacleField, NoAccumulatedErrorAndAnyOrder) {
  const Obstacle diagonal{7, -1.0, 3.0, kPi / 4.0, 1.0, 0.2};
  const ObstacleField field({diagonal}, 0.01);
  const Slot k = 123456;
  const Obstacle far = field.at(k)[0];
  const Obstacle expected = predictObstacle(diagonal, static_cast<double>(k) * 0.01);
  EXPECT_EQ(far.x, expected.x);
  EXPECT_EQ(far.y, expected.y);
  EXPECT_NEAR(far.x, -1.0 + 1234.56 * std::cos(kPi / 4.0), 1e-9);
  EXPECT_EQ(field.at(3)[0].x, field.at(3)[0].x);  // pure: querying again changes nothing
  EXPECT_NEAR(field.at(-100)[0].x, -1.0 - std::cos(kPi / 4.0), 1e-12);
}

TEST(ObstacleField, RejectsInvalid) {
  EXPECT_THROW(ObstacleField({}, 0.0), std::invalid_argument);
  EXPECT_THROW(ObstacleField({Obstacle{1, 0, 0, 0, -1.0, 0.1}}, 0.01), std::invalid_argument);
  EXPECT_THROW(ObstacleField({Obstacle{1, 0, 0, 0, 0.0, 0.0}}, 0.01), std::invalid_argument);
  EXPECT_TRUE(ObstacleField({}, 0.01).at(5).empty());
}

}  // namespace
}  // namespace ugv
