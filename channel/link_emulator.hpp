// One-way wireless link: decides, packet by packet, whether a packet is lost
// and, if not, how many slots it is delayed.
//
// The link follows the paper's "Wireless Communication Channel" model:
// quasi-static Rayleigh fading with one fading block per packet, and an
// independent delay uniform on {0, ..., tau_max} slots. The emulator only
// decides fates; queueing a delivered packet until its due slot is the job of
// DelayLine (channel/delay_line.hpp).
//
// Beyond the paper (LinkOptions): a Gilbert-Elliott chain or a measured trace
// may decide the losses (loss_model), and the fading blocks may be
// correlated in time (fading_doppler_hz > 0): the complex gain then follows
// the AR(1) process h_k = rho h_{k-1} + sqrt(1 - rho^2) w_k, w_k ~ CN(0, 1),
// with rho = J0(2 pi f_D T_block), the Clarke/Jakes autocorrelation at one
// block; |h_k|^2 stays Exp(1), so the marginal statistics are the paper's.
// Under kOutage the gain decides the loss as always; under kPaper with
// correlated fading a packet is lost when its block is among the deepest
// fades, beta^2 < -log(1 - Pe(1)), which keeps the paper's PER exactly and
// makes losses as correlated as the fades. Under kGilbertElliott and kTrace
// the gain is reported only.
//
// Randomness comes from RandomStreams named after the link:
//   "channel.<link_name>.fading"           independent gain, phase, the loss draw
//   "channel.<link_name>.delay"            the delay
//   "channel.<link_name>.fading_process"   correlated fading (only if f_D > 0)
//   "channel.<link_name>.gilbert_elliott"  the chain (only under that model)
// Each transmit() takes exactly three fading draws and one delay draw whatever
// the loss model, the SNR and the outcome. Hence, for a given seed and link
// name, the fading sequence is the same under every loss model and SNR,
// and the delay of the k-th packet does not depend on the SNR or on which
// earlier packets were lost: sweeping SNR changes which packets survive, not
// the delays they see. With the defaults (f_D = 0, kPaper) the fates are the
// paper model's, draw for draw.
#pragma once

#include <complex>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "channel/gilbert_elliott.hpp"
#include "channel/packet_error_model.hpp"
#include "channel/packet_trace.hpp"
#include "common/random_streams.hpp"

namespace ugv {

/// Link parameters. The defaults are the paper's nominal sensor-to-controller
/// link: 15 dB and 50 ms maximum latency at Ts = 10 ms. Its
/// controller-to-actuator link is 20 dB and 10 ms (snr_db = 20,
/// max_delay_slots = 1).
struct LinkOptions {
  /// Mean SNR, dB. The paper sweeps 5, 10, 15, 20 and 100 dB.
  double snr_db = 15.0;
  /// tau_max in slots (>= 0): the delay is uniform on {0, ..., tau_max}.
  int max_delay_slots = 5;
  /// Block length L in channel uses (>= 1); the paper's table uses 100.
  int block_length = 100;
  /// Code rate R in nats per channel use (> 0); the paper's table uses 1.
  double code_rate = 1.0;
  /// Rule that decides a loss; kPaper reproduces the paper's PER table.
  LossModel loss_model = LossModel::kPaper;
  /// The chain of kGilbertElliott (unused otherwise).
  GilbertElliottOptions gilbert_elliott;
  /// The packets kTrace replays, in send order, wrapping; non-empty under
  /// kTrace. Its delays replace the uniform ones (max_delay_slots must
  /// cover them).
  std::vector<PacketTraceRow> trace;
  /// Maximum Doppler frequency f_D of the fading, Hz (>= 0). 0: independent
  /// blocks, the paper's model.
  double fading_doppler_hz = 0.0;
  /// Time between two packets' blocks, s (> 0 when fading_doppler_hz > 0):
  /// one packet per slot, so the slot length Ts.
  double block_period_s = 0.01;
};

/// The loss probability per packet `options` implies: Pe(1) or the outage
/// probability at the mean SNR, the chain's stationary loss rate, or the
/// fraction of the trace's rows that are dropped.
double analyticalPacketErrorRate(const LinkOptions& options);

/// rho = J0(2 pi f_D T_block): correlation of consecutive fading blocks.
double fadingBlockCorrelation(double doppler_hz, double block_period_s);

/// The fate of one packet.
struct PacketFate {
  bool dropped = false;
  /// Slots between sending and delivery; 0 when dropped (except under
  /// kTrace, which replays the row's delay as given).
  int delay_slots = 0;
  /// Rayleigh amplitude beta of this packet's block, E[beta^2] = 1. Under
  /// kPaper it is reported but does not decide the loss (the paper's PER is
  /// evaluated at the mean SNR).
  double fading_gain = 0.0;
  /// Phase phi of this packet's block, uniform on [0, 2 pi) radians.
  double fading_phase = 0.0;
};

/// Counters of what a link has done so far; a plain value.
struct LinkStats {
  long packets = 0;
  long dropped = 0;
  /// Sum of delay_slots over delivered packets.
  long delivered_delay_sum_slots = 0;

  /// dropped / packets; 0 before the first packet.
  double packetErrorRate() const;
  /// Mean delay of delivered packets in slots; 0 if none was delivered.
  double meanDelaySlots() const;
};

/// Decides packet fates for one link.
///
/// Copyable: a copy continues the same fate sequence and statistics
/// independently of the original.
class LinkEmulator {
 public:
  /// Throws std::invalid_argument if `options` is outside its documented
  /// domain (non-finite SNR, negative tau_max, L < 1, R <= 0, a bad chain,
  /// an empty trace or one delayed beyond tau_max, a negative Doppler).
  /// `link_name` (e.g. "s2c", "c2a") names the link's random streams.
  LinkEmulator(const LinkOptions& options, std::uint64_t run_seed,
               std::string_view link_name);

  /// Decides the fate of the next packet sent on this link.
  PacketFate transmit();

  /// Analytical loss probability per packet under the configured model at
  /// the mean SNR; the empirical stats().packetErrorRate() tends to it.
  double packetErrorProbability() const { return error_probability_; }

  const LinkStats& stats() const { return stats_; }

 private:
  /// beta^2 and phase of the next block from the correlated process.
  std::pair<double, double> nextCorrelatedBlock();

  LinkOptions options_;
  double snr_linear_;
  double error_probability_;
  RandomStream fading_;
  RandomStream delay_;
  LinkStats stats_;
  /// Correlated fading (f_D > 0): its stream, rho, and the current gain.
  std::optional<RandomStream> fading_process_;
  double block_correlation_ = 0.0;
  std::complex<double> gain_;
  std::optional<GilbertElliottChain> chain_;
  std::size_t trace_position_ = 0;
};

}  // namespace ugv
