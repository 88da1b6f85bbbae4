#include "channel/link_emulator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ugv {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

const LinkOptions& validated(const LinkOptions& options) {
  if (std::isnan(options.snr_db) || std::isinf(options.snr_db)) {
    throw std::invalid_argument("LinkOptions.snr_db must be finite");
  }
  if (options.max_delay_slots < 0) {
    throw std::invalid_argument("LinkOptions.max_delay_slots must be >= 0");
  }
  if (options.block_length < 1) {
    throw std::invalid_argument("LinkOptions.block_length must be >= 1");
  }
  if (!(options.code_rate > 0.0) || !std::isfinite(options.code_rate)) {
    throw std::invalid_argument("LinkOptions.code_rate must be finite, > 0");
  }
  return options;
}

double analyticalLoss(const LinkOptions& options, double snr_linear) {
  switch (options.loss_model) {
    case LossModel::kPaper:
      return paperPacketErrorProbability(snr_linear, options.block_length,
                                         options.code_rate);
    case LossModel::kOutage:
      return outageProbability(snr_linear, options.code_rate);
  }
  throw std::invalid_argument("LinkOptions.loss_model is not a LossModel");
}

std::string streamName(std::string_view link_name, const char* purpose) {
  return "channel." + std::string(link_name) + "." + purpose;
}

}  // namespace

double LinkStats::packetErrorRate() const {
  return packets == 0
             ? 0.0
             : static_cast<double>(dropped) / static_cast<double>(packets);
}

double LinkStats::meanDelaySlots() const {
  const long delivered = packets - dropped;
  return delivered == 0 ? 0.0
                        : static_cast<double>(delivered_delay_sum_slots) /
                              static_cast<double>(delivered);
}

LinkEmulator::LinkEmulator(const LinkOptions& options, std::uint64_t run_seed,
                           std::string_view link_name)
    : options_(validated(options)),
      snr_linear_(dbToLinear(options.snr_db)),
      error_probability_(analyticalLoss(options_, snr_linear_)),
      fading_(run_seed, streamName(link_name, "fading")),
      delay_(run_seed, streamName(link_name, "delay")) {}

PacketFate LinkEmulator::transmit() {
  // Fixed draw pattern per packet; see the file comment of the header.
  // beta^2 ~ Exp(1) by inversion, so beta is Rayleigh with sigma^2 = 1/2.
  const double beta_squared = -std::log1p(-fading_.uniform());
  const double phase = kTwoPi * fading_.uniform();
  const double loss_draw = fading_.uniform();  // drawn even when unused
  const int delay =
      static_cast<int>(delay_.uniformInt(0, options_.max_delay_slots));

  bool dropped = false;
  switch (options_.loss_model) {
    case LossModel::kPaper:
      dropped = loss_draw < error_probability_;
      break;
    case LossModel::kOutage:
      dropped = std::log1p(snr_linear_ * beta_squared) < options_.code_rate;
      break;
  }

  ++stats_.packets;
  if (dropped) {
    ++stats_.dropped;
  } else {
    stats_.delivered_delay_sum_slots += delay;
  }
  return PacketFate{dropped, dropped ? 0 : delay, std::sqrt(beta_squared),
                    phase};
}

}  // namespace ugv
