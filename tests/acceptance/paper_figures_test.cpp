// The nominal scenarios over seeds 1 to 20, end to end through the whole
// single-process loop. Seeds 1-5 are the ones the controller was first tuned
// on; 6-20 were never used for tuning (suite UntunedSeeds). All are in the
// full tier (deploy/test.sh --full).
// On every run of every scenario: no collision and a true clearance of at
// least 0.15 m (the safety band is 0.20 m; docs/design.md, "Uncertainty
// margin"). Further:
//   circle (Experiment 1): mean Euclidean error <= the paper's 22.38 cm, and
//   <= 9.5 cm, the target's worst (seeds 1-20 give 8.46 cm median, 8.80
//   worst: the median's 9.0 is met too, and check_medians.py holds it after
//   the suite, docs/results.md);
//   point stabilisation (Experiment 3): steady-state error <= 1.0 cm and
//   within 5 cm of the goal for good by 3.5 s, the targets (seeds 1-20:
//   docs/results.md), heading at rest within 20 deg as a regression guard
//   (it is not observed: docs/results.md, horizon section; a parking
//   alignment that starts in the last 3 s of the run is still turning back
//   at its end: seeds 1-20 end within 3.1 deg, but 8 of held-out seeds
//   21-380 end 5-24 deg off); over
//   the worst channel of its table (5 dB, 50 ms) no collision and a mean
//   steady-state error <= 1.89 cm;
//   eight (Experiment 2): <= 15.5 cm, the target's worst (seeds 1-20 give
//   14.49 cm median, 14.78 worst: the median's 14.5 is met too, and
//   check_medians.py holds it after the suite). Its
//   13.48 cm is NOT reached with all eight obstacles: moving obstacle 4
//   (from (6.5, 3) heading -180 deg at 0.5 m/s) closes the way over static
//   obstacle 1 just when the reference runs there, and even a holonomic point
//   robot that knows every obstacle's future, without noise, tracks the eight
//   with 12.6-13.1 cm of mean error at best (deploy/experiments/
//   tracking_bound.py and its --lower side; docs/design.md, "Known gaps").
//   Without that obstacle the paper's figure is reached, which the second
//   suite checks on seeds 1-10 (a run takes about 30 s with the guided
//   grid; ten more would add some 2.5 min to the suite for a check that is
//   not one of issue 13's).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "tests/acceptance/run_scenario.hpp"

namespace ugv {
namespace {

// The eight's moving obstacles without the fourth (see above).
const char* const kEightWithoutFourthMovingObstacle =
    "obstacles.moving=[{x: 0.5, y: 2.5, heading_deg: 180, speed_mps: 0.25, radius_m: 0.25},"
    "{x: 4.0, y: 0.0, heading_deg: 90, speed_mps: 0.5, radius_m: 0.15},"
    "{x: -1.5, y: 6.0, heading_deg: -90, speed_mps: 0.2, radius_m: 0.1}]";

// Each run's error, for the medians over seeds 1-20 that ctest checks after
// the whole suite (check_medians.py; tests/CMakeLists.txt).
void recordRun(const std::string& name, int seed, const RunMetrics& m) {
  const std::filesystem::path dir(UGV_ACCEPTANCE_RUNS_DIR);
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / (name + "_seed" + std::to_string(seed) + ".yaml"));
  out.precision(17);
  out << "mean_position_error_m: " << m.mean_position_error_m << "\n";
  ASSERT_TRUE(out.good()) << "cannot record the run in " << dir;
}

class PaperFigures : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(PaperFigures, ReachedWithoutCollision) {
  const auto& [name, seed] = GetParam();
  const RunMetrics m = runScenario(name, seed);
  RecordProperty("mean_position_error_m", std::to_string(m.mean_position_error_m));
  RecordProperty("steady_state_position_error_m", std::to_string(m.steady_state_position_error_m));
  RecordProperty("min_clearance_m", std::to_string(m.min_clearance_m));
  recordRun(name, seed, m);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GE(m.min_clearance_m, 0.15);
  if (name == "circle") {
    EXPECT_LE(m.mean_position_error_m, 0.2238);
    EXPECT_LE(m.mean_position_error_m, 0.095);  // the target's worst, see above
  } else if (name == "eight") {
    EXPECT_LE(m.mean_position_error_m, 0.155);  // the target's worst, see above
  } else {
    EXPECT_LE(m.steady_state_position_error_m, 0.010);
    EXPECT_LE(m.settling_time_s, 3.5);
    EXPECT_LE(m.steady_state_heading_error_deg, 20.0);  // regression guard, see above
  }
}

class EightWithoutCrossing : public ::testing::TestWithParam<int> {};

TEST_P(EightWithoutCrossing, ReachesThePapersFigure) {
  const RunMetrics m = runScenario("eight", GetParam(), {kEightWithoutFourthMovingObstacle});
  RecordProperty("mean_position_error_m", std::to_string(m.mean_position_error_m));
  EXPECT_EQ(m.collisions, 0);
  EXPECT_LE(m.mean_position_error_m, 0.1348);
}

INSTANTIATE_TEST_SUITE_P(NominalSeeds, EightWithoutCrossing, ::testing::Range(1, 6));
INSTANTIATE_TEST_SUITE_P(UntunedSeeds, EightWithoutCrossing, ::testing::Range(6, 11));

// The worst row of the paper's channel table (S->C 5 dB, 70 % of the
// measurements lost, up to 50 ms late), where the paper still avoids the
// obstacle and parks 1.89 cm off the goal. Plans then often fail near the
// start, and a fallback that kept the old plan drove through the obstacle on
// seeds 2 and 4.
//
// At rest the estimate is about the mean of the readings that arrive: some
// 230 in the last 10 s, so its standard error is 0.1 m / sqrt(230) = 0.66 cm
// in range and 0.0349 rad * 2.12 m / sqrt(230) = 0.49 cm across. One seed
// may therefore park up to 3 sigma = sqrt(1.98^2 + 1.47^2) = 2.5 cm off (seed
// 1 does: 1.89 cm, its readings' range noise averaging +1.3 cm); the mean over
// the five seeds is held to the paper's figure.
TEST(WorstChannel, PointStabilisationStillAvoidsTheObstacle) {
  double sum_steady_state_m = 0.0;
  for (int seed = 1; seed <= 5; ++seed) {
    const RunMetrics m = runScenario("point_stabilization", seed,
                                     {"channel.sensor_to_controller.snr_db=5",
                                      "channel.sensor_to_controller.max_delay_ms=50"});
    RecordProperty("min_clearance_m_seed" + std::to_string(seed), std::to_string(m.min_clearance_m));
    EXPECT_EQ(m.collisions, 0) << "seed " << seed;
    EXPECT_LE(m.steady_state_position_error_m, 0.025) << "seed " << seed;
    sum_steady_state_m += m.steady_state_position_error_m;
  }
  EXPECT_LE(sum_steady_state_m / 5.0, 0.0189);
}

std::string runName(const ::testing::TestParamInfo<std::tuple<std::string, int>>& info) {
  return std::get<0>(info.param) + "_seed" + std::to_string(std::get<1>(info.param));
}

const auto kScenarios = ::testing::Values("circle", "eight", "point_stabilization");
INSTANTIATE_TEST_SUITE_P(NominalSeeds, PaperFigures, ::testing::Combine(kScenarios, ::testing::Range(1, 6)),
                         runName);
INSTANTIATE_TEST_SUITE_P(UntunedSeeds, PaperFigures, ::testing::Combine(kScenarios, ::testing::Range(6, 21)),
                         runName);

}  // namespace
}  // namespace ugv
