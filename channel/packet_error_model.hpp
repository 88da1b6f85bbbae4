// Packet error probability of one block over a quasi-static Rayleigh channel.
//
// Two loss models are offered, both functions of the mean SNR gamma (linear),
// the block length L (channel uses) and the code rate R (nats per channel use):
//
//  * kPaper: the finite-blocklength expression Pe(1) of Cao et al., eq. for
//    Pe(1), P0, phi and phi0, evaluated exactly as printed. This is what the
//    paper's table "COMMUNICATION CHANNEL STATUS COMPARISON" (PER column)
//    reports, evaluated at the mean SNR (not averaged over the fading).
//  * kOutage: the textbook outage probability P(log(1 + gamma beta^2) < R),
//    the infinite-blocklength limit, for comparison.
//
// Beyond the paper, a link can also lose packets by a Gilbert-Elliott chain
// (channel/gilbert_elliott.hpp) or replay a measured trace
// (channel/packet_trace.hpp); LinkEmulator applies them.
//
// All functions are pure; they throw std::invalid_argument on arguments
// outside their documented domain.
#pragma once

#include <optional>
#include <string_view>

namespace ugv {

/// Which rule decides whether a packet is lost; see the file comment.
enum class LossModel {
  kPaper,           ///< "paper": the paper's Pe(1) at the mean SNR
  kOutage,          ///< "outage": the block's outage, log(1 + gamma beta^2) < R
  kGilbertElliott,  ///< "gilbert_elliott": bursty loss by a two-state chain
  kTrace            ///< "trace": a measured trace replayed packet by packet
};

/// Parses the configuration spelling: "paper", "outage", "gilbert_elliott" or
/// "trace" (case-sensitive).
/// Returns empty for anything else, so the caller can report the bad value.
std::optional<LossModel> parseLossModel(std::string_view name);

/// The configuration spelling of `model`, the inverse of parseLossModel.
const char* toString(LossModel model);

/// 10^(db/10).
double dbToLinear(double db);

/// The paper's Pe(1) for SNR `snr_linear` (> 0, may be +inf), block length
/// `block_length` (>= 1) and code rate `code_rate` (> 0, nats per channel use):
///
///   Pe(1) = P0(R) + log(L)/L * phi * log(R) + (1/L) * phi0(R)
///   P0    = 1 - exp(a),                a = (-e^R - 1) / gamma
///   phi   = (-e^R / (2 gamma)) exp(a)
///   phi0  = (e^R / gamma) exp(a) (2 - a + log[1 / sqrt(2 - e (1 - e^{-2R}))])
///
/// Logarithms are natural. `a` keeps the printed sign, -(e^R + 1), rather than
/// the textbook e^R - 1: the printed form is what reproduces the paper's table
/// (0.696/0.312/0.112/0.037/0 at 5/10/15/20/100 dB for L = 100, R = 1), and
/// this library exists to reproduce that paper.
///
/// For R above R* = 0.5 log(e / (e - 2)) ~= 0.665, including the paper's
/// R = 1, the argument 2 - e (1 - e^{-2R}) is negative (-0.3504 at R = 1), so
/// the printed logarithm is not real. We take the real part of the principal
/// complex logarithm, -0.5 * log|2 - e (1 - e^{-2R})|, which is also the
/// printed value wherever the argument is positive; the imaginary part has no
/// meaning as a probability. At R = 1 this term is +0.5243. At R = R* it
/// diverges and the result clamps to 1 (for finite SNR).
///
/// The expression is an asymptotic expansion and can leave [0, 1] far from
/// its intended regime, so the result is clamped to [0, 1].
double paperPacketErrorProbability(double snr_linear, int block_length,
                                   double code_rate);

/// Outage probability of a Rayleigh block with mean SNR `snr_linear` (> 0,
/// may be +inf) at rate `code_rate` (> 0, nats per channel use):
/// 1 - exp(-(e^R - 1) / gamma), since gamma beta^2 is exponential with mean
/// gamma when E[beta^2] = 1.
double outageProbability(double snr_linear, double code_rate);

}  // namespace ugv
