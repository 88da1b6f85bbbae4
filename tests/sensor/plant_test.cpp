#include "sensor/plant.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tests/sensor/noiseless_plant.hpp"

#include "common/angles.hpp"

namespace ugv {
namespace {

TEST(Plant, OneNoiselessStepByHand) {
  PlantOptions o = noiselessPlantOptions();
  o.ts_s = 0.1;
  o.initial_pose = Pose{1.0, 2.0, 0.5};
  Plant plant(o, 1);
  EXPECT_EQ(plant.slot(), 0);

  const Input disturbed = plant.step(Input{1.0, 0.2});
  EXPECT_DOUBLE_EQ(disturbed.v, 1.0);
  EXPECT_DOUBLE_EQ(disturbed.omega, 0.2);
  // x = 1 + 0.1 cos(0.5), y = 2 + 0.1 sin(0.5), theta = 0.5 + 0.1 * 0.2.
  EXPECT_NEAR(plant.pose().x, 1.0877582561890373, 1e-15);
  EXPECT_NEAR(plant.pose().y, 2.0479425538604203, 1e-15);
  EXPECT_NEAR(plant.pose().theta, 0.52, 1e-15);
  EXPECT_EQ(plant.slot(), 1);
}

TEST(Plant, HeadingIsWrapped) {
  PlantOptions o = noiselessPlantOptions();
  o.initial_pose.theta = 3.1;
  Plant plant(o, 1);
  plant.step(Input{0.0, 10.0});  // 3.1 + 0.01 * 10 = 3.2 > pi
  EXPECT_NEAR(plant.pose().theta, 3.2 - 2.0 * kPi, 1e-12);

  o.initial_pose.theta = 7.0;  // wrapped on construction too
  EXPECT_NEAR(Plant(o, 1).pose().theta, 7.0 - 2.0 * kPi, 1e-12);
}

TEST(Plant, DisturbanceStatistics) {
  const PlantOptions o;  // sigma_v = 0.005, sigma_omega = 0.0349
  Plant plant(o, 42);
  const int n = 40000;
  double sum_v = 0, sum_w = 0, sq_v = 0, sq_w = 0;
  for (int i = 0; i < n; ++i) {
    const Input applied{0.3, -0.1};
    const Input d = plant.step(applied);
    const double dv = d.v - applied.v, dw = d.omega - applied.omega;
    sum_v += dv;
    sum_w += dw;
    sq_v += dv * dv;
    sq_w += dw * dw;
  }
  const double mean_v = sum_v / n, mean_w = sum_w / n;
  // Mean within 4 standard errors; std within 3 % (its standard error is 0.35 %).
  EXPECT_NEAR(mean_v, 0.0, 4.0 * 0.005 / std::sqrt(n));
  EXPECT_NEAR(mean_w, 0.0, 4.0 * 0.0349 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sq_v / n - mean_v * mean_v), 0.005, 0.03 * 0.005);
  EXPECT_NEAR(std::sqrt(sq_w / n - mean_w * mean_w), 0.0349, 0.03 * 0.0349);
  EXPECT_EQ(plant.slot(), n);
}

TEST(Plant, ZeroSigmaStillDrawsSoOtherComponentIsUnchanged) {
  PlantOptions with_v;
  PlantOptions without_v = with_v;
  without_v.input_speed_noise_std = 0.0;
  Plant a(with_v, 9), b(without_v, 9);
  for (int i = 0; i < 100; ++i) {
    const Input da = a.step(Input{});
    const Input db = b.step(Input{});
    EXPECT_EQ(db.v, 0.0);
    EXPECT_EQ(da.omega, db.omega);
  }
}

TEST(Plant, SeededDeterminism) {
  const PlantOptions o;
  Plant a(o, 5), b(o, 5), c(o, 6);
  bool differs = false;
  for (int i = 0; i < 50; ++i) {
    const Input u{0.5, 0.2};
    const Input da = a.step(u), db = b.step(u), dc = c.step(u);
    EXPECT_EQ(da.v, db.v);
    EXPECT_EQ(da.omega, db.omega);
    differs = differs || da.v != dc.v;
  }
  EXPECT_EQ(a.pose().x, b.pose().x);
  EXPECT_TRUE(differs);
}

TEST(Plant, RejectsInvalidOptions) {
  PlantOptions o;
  o.ts_s = 0.0;
  EXPECT_THROW(Plant(o, 1), std::invalid_argument);
  o = PlantOptions{};
  o.input_yaw_rate_noise_std = -1.0;
  EXPECT_THROW(Plant(o, 1), std::invalid_argument);
  o = PlantOptions{};
  o.initial_pose.x = std::nan("");
  EXPECT_THROW(Plant(o, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ugv
