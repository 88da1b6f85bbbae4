// Statistical and reproducibility checks of LinkEmulator. The seeds are fixed,
// so every check is deterministic; the tolerances (4 standard errors) say how
// far a correct implementation could drift for another seed.
#include "channel/link_emulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "channel/packet_error_model.hpp"

namespace ugv {
namespace {

constexpr std::uint64_t kSeed = 20240611;
constexpr long kPackets = 200000;
constexpr double kPi = 3.14159265358979323846;

std::vector<PacketFate> run(LinkEmulator& link, long packets) {
  std::vector<PacketFate> fates;
  fates.reserve(static_cast<std::size_t>(packets));
  for (long i = 0; i < packets; ++i) fates.push_back(link.transmit());
  return fates;
}

LinkOptions options(double snr_db, LossModel model, int max_delay_slots = 5) {
  LinkOptions o;
  o.snr_db = snr_db;
  o.loss_model = model;
  o.max_delay_slots = max_delay_slots;
  return o;
}

double binomialStandardError(double p, long n) {
  return std::sqrt(p * (1.0 - p) / static_cast<double>(n));
}

TEST(LinkOptions, DefaultsAreThePapersSensorToControllerLink) {
  const LinkOptions o;
  EXPECT_EQ(o.snr_db, 15.0);
  EXPECT_EQ(o.max_delay_slots, 5);
  EXPECT_EQ(o.block_length, 100);
  EXPECT_EQ(o.code_rate, 1.0);
  EXPECT_EQ(o.loss_model, LossModel::kPaper);
}

TEST(LinkEmulator, AnalyticalProbabilityFollowsTheModel) {
  const LinkEmulator paper(options(10.0, LossModel::kPaper), kSeed, "s2c");
  EXPECT_DOUBLE_EQ(paper.packetErrorProbability(),
                   paperPacketErrorProbability(10.0, 100, 1.0));
  const LinkEmulator outage(options(10.0, LossModel::kOutage), kSeed, "s2c");
  EXPECT_DOUBLE_EQ(outage.packetErrorProbability(),
                   outageProbability(10.0, 1.0));
}

TEST(LinkEmulator, EmpiricalDropRateMatchesAnalytical) {
  for (LossModel model : {LossModel::kPaper, LossModel::kOutage}) {
    for (double snr_db : {5.0, 15.0}) {
      LinkEmulator link(options(snr_db, model), kSeed, "s2c");
      long dropped = 0;
      for (const PacketFate& fate : run(link, kPackets))
        dropped += fate.dropped;
      const double p = link.packetErrorProbability();
      const double rate = static_cast<double>(dropped) / kPackets;
      EXPECT_NEAR(rate, p, 4.0 * binomialStandardError(p, kPackets))
          << toString(model) << " at " << snr_db << " dB";
      EXPECT_EQ(link.stats().packets, kPackets);
      EXPECT_EQ(link.stats().dropped, dropped);
      EXPECT_DOUBLE_EQ(link.stats().packetErrorRate(), rate);
    }
  }
}

TEST(LinkEmulator, FadingIsUnitPowerRayleighWithUniformPhase) {
  LinkEmulator link(options(15.0, LossModel::kOutage), kSeed, "s2c");
  double power_sum = 0.0;
  double phase_sum = 0.0;
  for (const PacketFate& fate : run(link, kPackets)) {
    ASSERT_GE(fate.fading_gain, 0.0);
    ASSERT_GE(fate.fading_phase, 0.0);
    ASSERT_LT(fate.fading_phase, 2.0 * kPi);
    power_sum += fate.fading_gain * fate.fading_gain;
    phase_sum += fate.fading_phase;
  }
  // beta^2 ~ Exp(1): mean 1, sd 1. Phase ~ U[0, 2 pi): mean pi, sd pi/sqrt(3).
  const double n = kPackets;
  EXPECT_NEAR(power_sum / n, 1.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(phase_sum / n, kPi, 4.0 * kPi / std::sqrt(3.0 * n));
}

TEST(LinkEmulator, DelayIsUniformOnZeroToTauMax) {
  constexpr int kTauMax = 5;
  LinkEmulator link(options(10.0, LossModel::kPaper, kTauMax), kSeed, "s2c");
  std::vector<long> counts(kTauMax + 1, 0);
  long delivered = 0;
  long delay_sum = 0;
  for (const PacketFate& fate : run(link, kPackets)) {
    if (fate.dropped) {
      EXPECT_EQ(fate.delay_slots, 0);
      continue;
    }
    ASSERT_GE(fate.delay_slots, 0);
    ASSERT_LE(fate.delay_slots, kTauMax);
    ++counts[static_cast<std::size_t>(fate.delay_slots)];
    ++delivered;
    delay_sum += fate.delay_slots;
  }
  const double q = 1.0 / (kTauMax + 1);
  for (int d = 0; d <= kTauMax; ++d) {
    const double freq = static_cast<double>(counts[d]) / delivered;
    EXPECT_NEAR(freq, q, 4.0 * binomialStandardError(q, delivered)) << d;
  }
  // Discrete uniform on {0..5}: mean 2.5, variance ((5+1)^2 - 1)/12 = 35/12.
  const double mean = static_cast<double>(delay_sum) / delivered;
  EXPECT_NEAR(mean, kTauMax / 2.0, 4.0 * std::sqrt(35.0 / 12.0 / delivered));
  EXPECT_EQ(link.stats().delivered_delay_sum_slots, delay_sum);
  EXPECT_DOUBLE_EQ(link.stats().meanDelaySlots(), mean);
}

TEST(LinkEmulator, ZeroMaxDelayMeansNoDelay) {
  LinkEmulator link(options(5.0, LossModel::kPaper, 0), kSeed, "c2a");
  for (const PacketFate& fate : run(link, 10000))
    EXPECT_EQ(fate.delay_slots, 0);
  EXPECT_EQ(link.stats().meanDelaySlots(), 0.0);
}

TEST(LinkEmulator, HundredDecibelsDropsNothing) {
  for (LossModel model : {LossModel::kPaper, LossModel::kOutage}) {
    LinkEmulator link(options(100.0, model), kSeed, "c2a");
    run(link, kPackets);
    EXPECT_EQ(link.stats().dropped, 0) << toString(model);
  }
}

TEST(LinkEmulator, SameSeedAndNameReproduceTheFates) {
  LinkEmulator a(options(10.0, LossModel::kPaper), kSeed, "s2c");
  LinkEmulator b(options(10.0, LossModel::kPaper), kSeed, "s2c");
  LinkEmulator other_name(options(10.0, LossModel::kPaper), kSeed, "c2a");
  LinkEmulator other_seed(options(10.0, LossModel::kPaper), kSeed + 1, "s2c");
  int name_differences = 0;
  int seed_differences = 0;
  for (int i = 0; i < 1000; ++i) {
    const PacketFate fa = a.transmit();
    const PacketFate fb = b.transmit();
    ASSERT_EQ(fa.dropped, fb.dropped);
    ASSERT_EQ(fa.delay_slots, fb.delay_slots);
    ASSERT_EQ(fa.fading_gain, fb.fading_gain);
    ASSERT_EQ(fa.fading_phase, fb.fading_phase);
    name_differences += other_name.transmit().fading_gain != fa.fading_gain;
    seed_differences += other_seed.transmit().fading_gain != fa.fading_gain;
  }
  EXPECT_EQ(name_differences, 1000);
  EXPECT_EQ(seed_differences, 1000);
}

TEST(LinkEmulator, CopyContinuesTheSameSequenceIndependently) {
  LinkEmulator original(options(10.0, LossModel::kPaper), kSeed, "s2c");
  run(original, 100);
  LinkEmulator copy = original;
  const std::vector<PacketFate> from_original = run(original, 100);
  const std::vector<PacketFate> from_copy = run(copy, 100);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(from_original[i].fading_gain, from_copy[i].fading_gain);
    EXPECT_EQ(from_original[i].delay_slots, from_copy[i].delay_slots);
  }
  EXPECT_EQ(copy.stats().packets, 200);
  EXPECT_EQ(original.stats().packets, 200);
}

// The delay of packet k is the same at every SNR (and under both models); the
// SNR only decides which packets survive. Likewise the fading realisation.
TEST(LinkEmulator, DelayAndFadingSequencesDoNotDependOnSnrOrModel) {
  LinkEmulator lossless(options(100.0, LossModel::kPaper), kSeed, "s2c");
  LinkEmulator lossy(options(5.0, LossModel::kPaper), kSeed, "s2c");
  LinkEmulator outage(options(5.0, LossModel::kOutage), kSeed, "s2c");
  long survivors = 0;
  for (int i = 0; i < 10000; ++i) {
    const PacketFate reference = lossless.transmit();
    ASSERT_FALSE(reference.dropped);
    for (const PacketFate& fate : {lossy.transmit(), outage.transmit()}) {
      EXPECT_EQ(fate.fading_gain, reference.fading_gain);
      EXPECT_EQ(fate.fading_phase, reference.fading_phase);
      if (!fate.dropped) {
        ++survivors;
        EXPECT_EQ(fate.delay_slots, reference.delay_slots) << i;
      }
    }
  }
  EXPECT_GT(survivors, 3000);  // ~30 % of 2 x 10000 survive at 5 dB
}

// Under kOutage the loss is exactly the outage event of that packet's block.
TEST(LinkEmulator, OutageDropsExactlyTheBlocksBelowRate) {
  LinkEmulator link(options(10.0, LossModel::kOutage), kSeed, "s2c");
  for (const PacketFate& fate : run(link, 10000)) {
    const double capacity =
        std::log1p(10.0 * fate.fading_gain * fate.fading_gain);
    EXPECT_EQ(fate.dropped, capacity < 1.0);
  }
}

TEST(LinkEmulator, RejectsInvalidOptions) {
  LinkOptions bad;
  bad.max_delay_slots = -1;
  EXPECT_THROW(LinkEmulator(bad, kSeed, "s2c"), std::invalid_argument);
  bad = LinkOptions{};
  bad.snr_db = std::nan("");
  EXPECT_THROW(LinkEmulator(bad, kSeed, "s2c"), std::invalid_argument);
  bad = LinkOptions{};
  bad.block_length = 0;
  EXPECT_THROW(LinkEmulator(bad, kSeed, "s2c"), std::invalid_argument);
  bad = LinkOptions{};
  bad.code_rate = 0.0;
  EXPECT_THROW(LinkEmulator(bad, kSeed, "s2c"), std::invalid_argument);
}

TEST(LinkStats, EmptyStatsAreZero) {
  const LinkStats stats;
  EXPECT_EQ(stats.packetErrorRate(), 0.0);
  EXPECT_EQ(stats.meanDelaySlots(), 0.0);
}

}  // namespace
}  // namespace ugv
