// The Gilbert-Elliott chain against its own stationary statistics. The
// tolerances are derived from the sampling error of each estimator:
//  * loss rate over n packets: the loss indicators are correlated through
//    the state, Cov(L_0, L_k) = (l_B - l_G)^2 pi_G pi_B lambda^k with
//    lambda = 1 - p_GB - p_BG, so Var(mean) = [p (1 - p) +
//    2 (l_B - l_G)^2 pi_G pi_B lambda / (1 - lambda)] / n;
//  * mean burst length: independent replicas (seeds), compared by their mean
//    and standard error.
// Both checks use 4.5 standard errors (a false failure about once in 1.5e5).
#include "channel/gilbert_elliott.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace ugv {
namespace {

constexpr double kStandardErrors = 4.5;

GilbertElliottOptions chain(double gb, double bg, double lg, double lb) {
  GilbertElliottOptions o;
  o.p_good_to_bad = gb;
  o.p_bad_to_good = bg;
  o.loss_good = lg;
  o.loss_bad = lb;
  return o;
}

std::vector<bool> losses(const GilbertElliottOptions& options, std::uint64_t seed, long packets) {
  GilbertElliottChain c(options, seed, "s2c");
  std::vector<bool> lost;
  for (long i = 0; i < packets; ++i) lost.push_back(c.nextLost());
  return lost;
}

double lossRateStandardError(const GilbertElliottOptions& o, long n) {
  const double p = o.lossRate(), bad = o.stationaryBadProbability();
  const double lambda = 1.0 - o.p_good_to_bad - o.p_bad_to_good;
  const double spread = (o.loss_bad - o.loss_good) * (o.loss_bad - o.loss_good) * bad * (1.0 - bad);
  return std::sqrt((p * (1.0 - p) + 2.0 * spread * lambda / (1.0 - lambda)) / static_cast<double>(n));
}

double meanBurst(const std::vector<bool>& lost) {
  long lost_count = 0, bursts = 0;
  for (std::size_t k = 0; k < lost.size(); ++k) {
    lost_count += lost[k];
    bursts += lost[k] && (k == 0 || !lost[k - 1]);
  }
  return bursts == 0 ? 0.0 : static_cast<double>(lost_count) / static_cast<double>(bursts);
}

const std::vector<GilbertElliottOptions> kChains = {
    chain(0.02, 0.25, 0.01, 0.8), chain(0.1, 0.3, 0.0, 1.0), chain(0.005, 0.05, 0.05, 0.5),
    chain(0.3, 0.6, 0.2, 0.9), chain(0.03, 0.2, 0.0, 0.85)};

TEST(GilbertElliottOptions, StationaryFiguresByHand) {
  // p_GB 0.1, p_BG 0.3: pi_B = 1/4; loss 0 / 1: rate 1/4, bursts 1/p_BG.
  const GilbertElliottOptions o = chain(0.1, 0.3, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(o.stationaryBadProbability(), 0.25);
  EXPECT_DOUBLE_EQ(o.lossRate(), 0.25);
  EXPECT_NEAR(o.meanBurstLength(), 1.0 / 0.3, 1e-12);
  // Equal losses in both states: i.i.d. Bernoulli(l), bursts 1 / (1 - l).
  const GilbertElliottOptions flat = chain(0.2, 0.4, 0.3, 0.3);
  EXPECT_NEAR(flat.lossRate(), 0.3, 1e-15);
  EXPECT_NEAR(flat.meanBurstLength(), 1.0 / 0.7, 1e-12);
  EXPECT_EQ(chain(0.1, 0.3, 0.0, 0.0).meanBurstLength(), 0.0);
}

TEST(GilbertElliottChain, LossRateMatchesTheStationaryRate) {
  constexpr long kPackets = 400000;
  for (const GilbertElliottOptions& o : kChains) {
    const std::vector<bool> lost = losses(o, 11, kPackets);
    const double rate = static_cast<double>(std::count(lost.begin(), lost.end(), true)) / kPackets;
    EXPECT_NEAR(rate, o.lossRate(), kStandardErrors * lossRateStandardError(o, kPackets))
        << "chain " << o.p_good_to_bad << " " << o.p_bad_to_good << " " << o.loss_good << " " << o.loss_bad;
  }
}

TEST(GilbertElliottChain, MeanBurstLengthMatchesTheChain) {
  constexpr int kReplicas = 20;
  constexpr long kPackets = 50000;
  for (const GilbertElliottOptions& o : kChains) {
    std::vector<double> bursts;
    for (int r = 0; r < kReplicas; ++r) bursts.push_back(meanBurst(losses(o, 100 + r, kPackets)));
    const double mean = std::accumulate(bursts.begin(), bursts.end(), 0.0) / kReplicas;
    double squares = 0.0;
    for (double b : bursts) squares += (b - mean) * (b - mean);
    const double standard_error = std::sqrt(squares / (kReplicas - 1) / kReplicas);
    EXPECT_NEAR(mean, o.meanBurstLength(), kStandardErrors * standard_error)
        << "chain " << o.p_good_to_bad << " " << o.p_bad_to_good << " " << o.loss_good << " " << o.loss_bad;
  }
}

TEST(GilbertElliottChain, SameSeedSameLossesOtherSeedOthers) {
  const GilbertElliottOptions o = kChains[0];
  EXPECT_EQ(losses(o, 5, 5000), losses(o, 5, 5000));
  EXPECT_NE(losses(o, 5, 5000), losses(o, 6, 5000));
}

TEST(GilbertElliottChain, RejectsImpossibleChains) {
  EXPECT_THROW(GilbertElliottChain(chain(0.0, 0.0, 0.0, 1.0), 1, "s2c"), std::invalid_argument);
  EXPECT_THROW(GilbertElliottChain(chain(1.5, 0.1, 0.0, 1.0), 1, "s2c"), std::invalid_argument);
  EXPECT_THROW(GilbertElliottChain(chain(0.1, 0.1, -0.1, 1.0), 1, "s2c"), std::invalid_argument);
  EXPECT_THROW(GilbertElliottChain(chain(0.1, 0.1, 0.0, NAN), 1, "s2c"), std::invalid_argument);
}

}  // namespace
}  // namespace ugv
