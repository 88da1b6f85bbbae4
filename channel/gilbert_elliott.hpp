// Gilbert-Elliott bursty loss: a two-state Markov chain (good, bad) with a
// loss probability per state. Packet k is lost with the loss probability of
// the state the chain is in at k; then the chain moves on. The first state is
// drawn from the stationary distribution, so every packet has the stationary
// statistics (no transient to discard).
//
// Randomness: one RandomStream ("channel.<link>.gilbert_elliott"), one draw
// for the first state and exactly two per packet (the loss, the transition),
// whatever the outcome.
//
// Copyable: a copy continues the same sequence independently.
#pragma once

#include <cstdint>
#include <string_view>

#include "common/random_streams.hpp"

namespace ugv {

/// The chain's parameters, all probabilities in [0, 1]. The defaults give a
/// mean loss rate of 1/26 ~ 3.8 % in bursts of 4 packets on average.
struct GilbertElliottOptions {
  /// P(bad at k+1 | good at k).
  double p_good_to_bad = 0.01;
  /// P(good at k+1 | bad at k). p_good_to_bad + p_bad_to_good must be > 0.
  double p_bad_to_good = 0.25;
  /// Loss probability in the good state.
  double loss_good = 0.0;
  /// Loss probability in the bad state.
  double loss_bad = 1.0;

  /// Stationary P(bad) = p_good_to_bad / (p_good_to_bad + p_bad_to_good).
  double stationaryBadProbability() const;
  /// Stationary loss rate: (1 - pi_bad) loss_good + pi_bad loss_bad.
  double lossRate() const;
  /// Stationary P(packet k-1 lost and packet k lost).
  double consecutiveLossProbability() const;
  /// Mean length of a run of consecutive losses (a burst):
  /// lossRate / (lossRate - consecutiveLossProbability), since every burst
  /// starts at exactly one loss preceded by a delivery. 0 if nothing is lost.
  double meanBurstLength() const;
};

class GilbertElliottChain {
 public:
  /// Throws std::invalid_argument if a probability is outside [0, 1] or the
  /// chain cannot leave either state (both transition probabilities 0).
  GilbertElliottChain(const GilbertElliottOptions& options, std::uint64_t run_seed, std::string_view link_name);

  /// Whether the next packet is lost.
  bool nextLost();
  bool bad() const { return bad_; }

 private:
  GilbertElliottOptions options_;
  RandomStream stream_;
  bool bad_ = false;
};

}  // namespace ugv
