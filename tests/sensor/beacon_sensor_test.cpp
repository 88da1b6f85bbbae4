#include "sensor/beacon_sensor.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "common/angles.hpp"

namespace ugv {
namespace {

TEST(BeaconModel, KnownPoses) {
  const RangeBearing a = beaconRangeBearing(Pose{3.0, 4.0, 1.0});
  EXPECT_DOUBLE_EQ(a.range, 5.0);
  EXPECT_NEAR(a.bearing, 0.9272952180016122, 1e-15);  // atan2(4, 3)

  // Third quadrant: atan2 gives -3pi/4 where the printed arctan(y/x) gives pi/4.
  const RangeBearing b = beaconRangeBearing(Pose{-1.0, -1.0, 0.0});
  EXPECT_NEAR(b.range, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(b.bearing, -0.75 * kPi, 1e-15);

  // On the negative x axis the bearing is +pi from either side of zero.
  EXPECT_DOUBLE_EQ(beaconRangeBearing(Pose{-2.0, 0.0, 0.0}).bearing, kPi);
  EXPECT_DOUBLE_EQ(beaconRangeBearing(Pose{-2.0, -0.0, 0.0}).bearing, kPi);
}

TEST(BeaconModel, AtTheBeaconIsFinite) {
  const RangeBearing z = beaconRangeBearing(Pose{0.0, 0.0, 2.0});
  EXPECT_EQ(z.range, 0.0);
  EXPECT_EQ(z.bearing, 0.0);
  EXPECT_TRUE(beaconJacobian(Pose{}).isZero());
}

TEST(BeaconModel, JacobianMatchesFiniteDifferences) {
  const Pose s{-1.3, 0.7, 0.4};
  const Eigen::Matrix<double, 2, 3> c = beaconJacobian(s);
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    Pose plus = s, minus = s;
    double* p = j == 0 ? &plus.x : j == 1 ? &plus.y : &plus.theta;
    double* m = j == 0 ? &minus.x : j == 1 ? &minus.y : &minus.theta;
    *p += h;
    *m -= h;
    const RangeBearing zp = beaconRangeBearing(plus), zm = beaconRangeBearing(minus);
    EXPECT_NEAR(c(0, j), (zp.range - zm.range) / (2 * h), 1e-8);
    EXPECT_NEAR(c(1, j), wrapAngle(zp.bearing - zm.bearing) / (2 * h), 1e-8);
  }
}

TEST(BeaconModel, PoseFromRangeBearingInverts) {
  const Pose s{-2.5, 1.5, 0.0};
  const Pose back = poseFromRangeBearing(beaconRangeBearing(s), 0.3);
  EXPECT_NEAR(back.x, s.x, 1e-14);
  EXPECT_NEAR(back.y, s.y, 1e-14);
  EXPECT_EQ(back.theta, 0.3);  // heading is the caller's, not observed
}

TEST(BeaconSensor, NoiselessEqualsModel) {
  BeaconSensor sensor(BeaconSensorOptions{0.0, 0.0}, 3);
  const RangeBearing z = sensor.measure(Pose{3.0, 4.0, 0.0});
  EXPECT_DOUBLE_EQ(z.range, 5.0);
  EXPECT_NEAR(z.bearing, 0.9272952180016122, 1e-15);
  const RangeBearing at_beacon = sensor.measure(Pose{});
  EXPECT_EQ(at_beacon.range, 0.0);
  EXPECT_EQ(at_beacon.bearing, 0.0);
}

TEST(BeaconSensor, NoisyAtTheBeaconIsFinite) {
  BeaconSensor sensor(BeaconSensorOptions{}, 3);
  for (int i = 0; i < 100; ++i) {
    const RangeBearing z = sensor.measure(Pose{});
    EXPECT_TRUE(std::isfinite(z.range));
    EXPECT_TRUE(std::isfinite(z.bearing));
  }
}

TEST(BeaconSensor, NoiseStatistics) {
  const BeaconSensorOptions o;  // sigma_r = 0.1, sigma_alpha = 0.0349
  BeaconSensor sensor(o, 11);
  const Pose s{3.0, 4.0, 0.0};
  const RangeBearing clean = beaconRangeBearing(s);
  const int n = 40000;
  double sum_r = 0, sum_a = 0, sq_r = 0, sq_a = 0;
  for (int i = 0; i < n; ++i) {
    const RangeBearing z = sensor.measure(s);
    const double er = z.range - clean.range, ea = wrapAngle(z.bearing - clean.bearing);
    sum_r += er;
    sum_a += ea;
    sq_r += er * er;
    sq_a += ea * ea;
  }
  const double mr = sum_r / n, ma = sum_a / n;
  EXPECT_NEAR(mr, 0.0, 4.0 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(ma, 0.0, 4.0 * 0.0349 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sq_r / n - mr * mr), 0.1, 0.003);
  EXPECT_NEAR(std::sqrt(sq_a / n - ma * ma), 0.0349, 0.03 * 0.0349);
}

TEST(BeaconSensor, BearingWrappedAfterNoise) {
  BeaconSensor sensor(BeaconSensorOptions{}, 5);
  bool saw_negative = false, saw_positive = false;
  for (int i = 0; i < 1000; ++i) {
    const double a = sensor.measure(Pose{-1.0, 0.0, 0.0}).bearing;  // clean bearing pi
    EXPECT_GT(a, -kPi);
    EXPECT_LE(a, kPi);
    EXPECT_GT(std::abs(a), kPi - 0.3);
    saw_negative = saw_negative || a < 0.0;
    saw_positive = saw_positive || a > 0.0;
  }
  EXPECT_TRUE(saw_negative && saw_positive);
}

TEST(BeaconSensor, SeededDeterminismAndValidation) {
  BeaconSensor a(BeaconSensorOptions{}, 8), b(BeaconSensorOptions{}, 8);
  for (int i = 0; i < 20; ++i) {
    const Pose s{1.0, 2.0, 0.0};
    EXPECT_EQ(a.measure(s).range, b.measure(s).range);
  }
  EXPECT_THROW(BeaconSensor(BeaconSensorOptions{-0.1, 0.0}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ugv
