// Closed-form checks of the packet error models against the paper's table and
// against values derived by hand.
#include "channel/packet_error_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ugv {
namespace {

constexpr int kPaperBlockLength = 100;
constexpr double kPaperRate = 1.0;

double paperPer(double snr_db) {
  return paperPacketErrorProbability(dbToLinear(snr_db), kPaperBlockLength,
                                     kPaperRate);
}

TEST(DbToLinear, KnownPoints) {
  EXPECT_DOUBLE_EQ(dbToLinear(0.0), 1.0);
  EXPECT_DOUBLE_EQ(dbToLinear(10.0), 10.0);
  EXPECT_DOUBLE_EQ(dbToLinear(20.0), 100.0);
  EXPECT_NEAR(dbToLinear(3.0), 1.99526231, 1e-8);
}

// Table "COMMUNICATION CHANNEL STATUS COMPARISON", PER column, L = 100, R = 1.
TEST(PaperPacketErrorProbability, MatchesPaperTable) {
  struct Row {
    double snr_db;
    double per;
  };
  const Row table[] = {
      {5.0, 0.696}, {10.0, 0.312}, {15.0, 0.112}, {20.0, 0.037}, {100.0, 0.0}};
  for (const Row& row : table) {
    EXPECT_NEAR(paperPer(row.snr_db), row.per, 0.006) << row.snr_db << " dB";
  }
}

// By hand at 15 dB, L = 100, R = 1 (log(R) = 0, so the phi term vanishes):
//   gamma = 10^1.5                       = 31.6227766
//   a     = (-e - 1) / gamma             = -3.7182818 / 31.6227766 = -0.1175824
//   exp(a)                               = 0.8890673
//   P0    = 1 - exp(a)                   = 0.1109327
//   z     = 2 - e (1 - e^-2) = 2 - 2.7182818 * 0.8646647 = -0.3504024
//   Re log(1/sqrt(z)) = -0.5 log|z|      = 0.5243366
//   phi0  = (e / gamma) exp(a) (2 - a + 0.5243366)
//         = 0.0859596 * 0.8890673 * 2.6419190 = 0.2019057
//   Pe    = P0 + phi0 / 100              = 0.1109327 + 0.0020191 = 0.1129518
TEST(PaperPacketErrorProbability, HandDerivedAt15dB) {
  EXPECT_NEAR(paperPer(15.0), 0.1129518, 1e-6);
}

// With R = e the log(R) term is live: log(R) = 1. By hand at gamma = 100,
// L = 100:
//   e^R = 15.1542622, a = -16.1542622 / 100 = -0.1615426, exp(a) = 0.8508303
//   P0   = 0.1491697
//   phi  = -(15.1542622 / 200) * 0.8508303 = -0.0644685
//   z    = 2 - e (1 - e^{-2e}) = 2 - 2.7182818 * 0.9956446 = -0.7064453
//   -0.5 log|z| = 0.1737548
//   phi0 = (15.1542622 / 100) * 0.8508303 * (2 + 0.1615426 + 0.1737548)
//        = 0.1289370 * 2.3352974 = 0.3011064
//   Pe   = 0.1491697 + (log(100)/100) * (-0.0644685) + 0.3011064 / 100
//        = 0.1491697 - 0.0029689 + 0.0030111 = 0.1492119
TEST(PaperPacketErrorProbability, HandDerivedWithRateTerm) {
  EXPECT_NEAR(paperPacketErrorProbability(100.0, 100, std::exp(1.0)), 0.1492119,
              1e-6);
}

TEST(PaperPacketErrorProbability, MonotoneInSnrAndClamped) {
  double previous = 1.0;
  for (double db = -10.0; db <= 40.0; db += 1.0) {
    const double pe = paperPer(db);
    EXPECT_GE(pe, 0.0);
    EXPECT_LE(pe, 1.0);
    EXPECT_LE(pe, previous) << db << " dB";
    previous = pe;
  }
  EXPECT_EQ(paperPacketErrorProbability(std::numeric_limits<double>::infinity(),
                                        100, 1.0),
            0.0);
}

TEST(PaperPacketErrorProbability, RejectsInvalidArguments) {
  EXPECT_THROW(paperPacketErrorProbability(0.0, 100, 1.0),
               std::invalid_argument);
  EXPECT_THROW(paperPacketErrorProbability(std::nan(""), 100, 1.0),
               std::invalid_argument);
  EXPECT_THROW(paperPacketErrorProbability(10.0, 0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(paperPacketErrorProbability(10.0, 100, 0.0),
               std::invalid_argument);
}

// By hand at 10 dB, R = 1: (e - 1) / 10 = 0.1718282,
// exp(-0.1718282) = 0.8421239, so P_out = 0.1578761.
TEST(OutageProbability, HandDerivedAt10dB) {
  EXPECT_NEAR(outageProbability(dbToLinear(10.0), 1.0), 0.1578761, 1e-7);
}

TEST(OutageProbability, Limits) {
  EXPECT_EQ(outageProbability(std::numeric_limits<double>::infinity(), 1.0),
            0.0);
  // High SNR: P_out ~= (e^R - 1) / gamma, kept accurate by expm1.
  EXPECT_NEAR(outageProbability(1e10, 1.0) / 1.718281828459045e-10, 1.0, 1e-9);
  EXPECT_GT(outageProbability(1e-3, 1.0), 0.999);
  EXPECT_THROW(outageProbability(-1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(outageProbability(10.0, -1.0), std::invalid_argument);
}

TEST(LossModelNames, ParseAndPrintRoundTrip) {
  EXPECT_EQ(parseLossModel("paper"), LossModel::kPaper);
  EXPECT_EQ(parseLossModel("outage"), LossModel::kOutage);
  EXPECT_FALSE(parseLossModel("Paper").has_value());
  EXPECT_FALSE(parseLossModel("").has_value());
  EXPECT_STREQ(toString(LossModel::kPaper), "paper");
  EXPECT_STREQ(toString(LossModel::kOutage), "outage");
  for (LossModel m : {LossModel::kPaper, LossModel::kOutage}) {
    EXPECT_EQ(parseLossModel(toString(m)), m);
  }
}

}  // namespace
}  // namespace ugv
