// The channel models beyond the paper as LinkEmulator applies them:
// correlated fading (Doppler), Gilbert-Elliott loss and trace replay.
// Tolerances are standard errors of the estimators (see each test).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "channel/link_emulator.hpp"

namespace ugv {
namespace {

constexpr long kPackets = 200000;

std::vector<PacketFate> run(const LinkOptions& options, std::uint64_t seed, long packets) {
  LinkEmulator link(options, seed, "s2c");
  std::vector<PacketFate> fates;
  for (long i = 0; i < packets; ++i) fates.push_back(link.transmit());
  return fates;
}

LinkOptions fading(LossModel model, double snr_db, double doppler_hz) {
  LinkOptions o;
  o.loss_model = model;
  o.snr_db = snr_db;
  o.fading_doppler_hz = doppler_hz;
  o.block_period_s = 0.01;
  return o;
}

/// Lag-1 autocorrelation of the drop indicators.
double dropAutocorrelation(const std::vector<PacketFate>& fates) {
  double mean = 0.0;
  for (const PacketFate& f : fates) mean += f.dropped;
  mean /= fates.size();
  double lag0 = 0.0, lag1 = 0.0;
  for (std::size_t k = 0; k < fates.size(); ++k) {
    const double x = fates[k].dropped - mean;
    lag0 += x * x;
    if (k > 0) lag1 += x * (fates[k - 1].dropped - mean);
  }
  return lag1 / lag0;
}

double dropRate(const std::vector<PacketFate>& fates) {
  long dropped = 0;
  for (const PacketFate& f : fates) dropped += f.dropped;
  return static_cast<double>(dropped) / fates.size();
}

TEST(FadingCorrelation, IsBesselJ0OfTheDopplerPhasePerBlock) {
  EXPECT_EQ(fadingBlockCorrelation(0.0, 0.01), 1.0);
  // J0(2.404825557695773) = 0: the first zero.
  EXPECT_NEAR(fadingBlockCorrelation(2.404825557695773 / (2 * M_PI * 0.01), 0.01), 0.0, 1e-12);
  // J0(0.2 pi) = sum_k (-1)^k (0.1 pi)^(2k) / k!^2 = 0.90371264209246...
  EXPECT_NEAR(fadingBlockCorrelation(10.0, 0.01), 0.9037126420924664, 1e-12);
}

TEST(CorrelatedFading, GainsAreUnitPowerAndCorrelatedAsJ0) {
  // E|h|^2 = 1 and E[beta_k^2 beta_{k+1}^2] - 1 = rho^2 for complex Gaussian h
  // (Isserlis); both estimated within 4.5 standard errors, the latter with
  // an effective sample size shrunk by the correlation.
  for (double doppler : {2.0, 10.0, 30.0}) {
    const double rho = fadingBlockCorrelation(doppler, 0.01);
    const auto fates = run(fading(LossModel::kOutage, 10.0, doppler), 3, kPackets);
    double power = 0.0, lagged = 0.0;
    for (std::size_t k = 0; k < fates.size(); ++k) {
      const double p = fates[k].fading_gain * fates[k].fading_gain;
      power += p;
      if (k > 0) lagged += p * fates[k - 1].fading_gain * fates[k - 1].fading_gain;
    }
    power /= fates.size();
    lagged /= fates.size() - 1;
    // Var(beta^2) = 1; the sum of its autocorrelations is (1 + rho^2) / (1 - rho^2).
    const double effective = kPackets * (1.0 - rho * rho) / (1.0 + rho * rho);
    EXPECT_NEAR(power, 1.0, 4.5 / std::sqrt(effective)) << doppler;
    EXPECT_NEAR(lagged - 1.0, rho * rho, 4.5 * std::sqrt(8.0 / effective)) << doppler;
  }
}

TEST(CorrelatedFading, DropAutocorrelationGrowsAsTheDopplerFalls) {
  for (LossModel model : {LossModel::kOutage, LossModel::kPaper}) {
    double previous = -1.0;
    for (double doppler : {40.0, 15.0, 5.0, 1.0}) {
      const double r = dropAutocorrelation(run(fading(model, 10.0, doppler), 9, kPackets));
      EXPECT_GT(r, previous) << toString(model) << " at " << doppler << " Hz";
      previous = r;
    }
    EXPECT_GT(previous, 0.9) << toString(model);  // 1 Hz: rho = 0.998, long fades
    // Independent blocks: zero within 4.5 / sqrt(n).
    EXPECT_NEAR(dropAutocorrelation(run(fading(model, 10.0, 0.0), 9, kPackets)), 0.0, 4.5 / std::sqrt(kPackets));
  }
}

TEST(CorrelatedFading, PaperModelKeepsThePapersLossRate) {
  // Losses are the deepest Pe-quantile of Exp(1) fades, so the rate is Pe;
  // correlated samples: the variance grows by about the mean fade length.
  const LinkOptions o = fading(LossModel::kPaper, 10.0, 10.0);
  const double pe = paperPacketErrorProbability(dbToLinear(10.0), 100, 1.0);
  const auto fates = run(o, 21, kPackets);
  const double r = dropAutocorrelation(fates);
  const double inflation = (1.0 + r) / (1.0 - r);
  EXPECT_NEAR(dropRate(fates), pe, 4.5 * std::sqrt(pe * (1 - pe) * inflation / kPackets));
  EXPECT_DOUBLE_EQ(LinkEmulator(o, 1, "s2c").packetErrorProbability(), pe);
}

TEST(CorrelatedFading, DelaysDoNotDependOnTheFadingModel) {
  LinkOptions paper = fading(LossModel::kOutage, 100.0, 0.0);  // nothing lost
  LinkOptions correlated = fading(LossModel::kOutage, 100.0, 7.0);
  const auto a = run(paper, 4, 5000), b = run(correlated, 4, 5000);
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].delay_slots, b[k].delay_slots) << k;
}

TEST(GilbertElliottLink, LossRateIsTheChainsAndDelaysAreTheUniformOnes) {
  LinkOptions o;
  o.loss_model = LossModel::kGilbertElliott;
  o.gilbert_elliott = GilbertElliottOptions{0.05, 0.2, 0.0, 1.0};
  EXPECT_DOUBLE_EQ(analyticalPacketErrorRate(o), 0.2);
  const auto fates = run(o, 8, kPackets);
  // Standard error with the chain's correlation (see gilbert_elliott_test).
  const double lambda = 0.75, p = 0.2;
  const double se = std::sqrt((p * (1 - p) + 2 * 0.2 * 0.8 * lambda / (1 - lambda)) / kPackets);
  EXPECT_NEAR(dropRate(fates), 0.2, 4.5 * se);
  LinkOptions lossless;
  lossless.snr_db = 100.0;
  const auto plain = run(lossless, 8, kPackets);
  for (std::size_t k = 0; k < fates.size(); ++k) {
    if (!fates[k].dropped) {
      ASSERT_EQ(fates[k].delay_slots, plain[k].delay_slots) << k;
    }
  }
}

TEST(TraceLink, ReplaysTheTraceRowByRowAndWraps) {
  LinkOptions o;
  o.loss_model = LossModel::kTrace;
  o.max_delay_slots = 4;
  o.trace = {{false, 3}, {true, 0}, {false, 0}, {true, 2}, {false, 4}};
  EXPECT_DOUBLE_EQ(analyticalPacketErrorRate(o), 0.4);
  LinkEmulator link(o, 1, "s2c");
  for (int k = 0; k < 23; ++k) {
    const PacketFate fate = link.transmit();
    const PacketTraceRow& row = o.trace[k % o.trace.size()];
    ASSERT_EQ(fate.dropped, row.dropped) << k;
    ASSERT_EQ(fate.delay_slots, row.delay_slots) << k;
  }
  EXPECT_EQ(link.stats().dropped, 9);  // rows 1 and 3 of each period: 4 + 4 + 1
  EXPECT_EQ(link.stats().delivered_delay_sum_slots, 4 * 7 + 3);  // 3 + 0 + 4 a period, then 3 + 0
}

TEST(TraceLink, RejectsEmptyTracesAndDelaysBeyondTauMax) {
  LinkOptions o;
  o.loss_model = LossModel::kTrace;
  EXPECT_THROW(LinkEmulator(o, 1, "s2c"), std::invalid_argument);
  o.max_delay_slots = 2;
  o.trace = {{false, 3}};
  EXPECT_THROW(LinkEmulator(o, 1, "s2c"), std::invalid_argument);
  LinkOptions negative;
  negative.fading_doppler_hz = -1.0;
  EXPECT_THROW(LinkEmulator(negative, 1, "s2c"), std::invalid_argument);
}

}  // namespace
}  // namespace ugv
