#include "channel/link_emulator.hpp"

#include <cmath>
#include <tuple>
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
  if (!(options.fading_doppler_hz >= 0.0) || !std::isfinite(options.fading_doppler_hz)) {
    throw std::invalid_argument("LinkOptions.fading_doppler_hz must be finite, >= 0");
  }
  if (options.fading_doppler_hz > 0.0 && !(options.block_period_s > 0.0)) {
    throw std::invalid_argument("LinkOptions.block_period_s must be > 0 with correlated fading");
  }
  if (options.loss_model == LossModel::kTrace) {
    if (options.trace.empty()) throw std::invalid_argument("LinkOptions.trace must not be empty under kTrace");
    for (const PacketTraceRow& row : options.trace) {
      if (row.delay_slots < 0 || row.delay_slots > options.max_delay_slots) {
        throw std::invalid_argument("LinkOptions.trace delays must be in [0, max_delay_slots]");
      }
    }
  }
  return options;
}

std::string streamName(std::string_view link_name, const char* purpose) {
  return "channel." + std::string(link_name) + "." + purpose;
}

}  // namespace

double analyticalPacketErrorRate(const LinkOptions& options) {
  const double snr_linear = dbToLinear(options.snr_db);
  switch (options.loss_model) {
    case LossModel::kPaper:
      return paperPacketErrorProbability(snr_linear, options.block_length, options.code_rate);
    case LossModel::kOutage:
      return outageProbability(snr_linear, options.code_rate);
    case LossModel::kGilbertElliott:
      return options.gilbert_elliott.lossRate();
    case LossModel::kTrace: {
      long dropped = 0;
      for (const PacketTraceRow& row : options.trace) dropped += row.dropped;
      return options.trace.empty() ? 0.0 : static_cast<double>(dropped) / static_cast<double>(options.trace.size());
    }
  }
  throw std::invalid_argument("LinkOptions.loss_model is not a LossModel");
}

double fadingBlockCorrelation(double doppler_hz, double block_period_s) {
  return std::cyl_bessel_j(0.0, kTwoPi * doppler_hz * block_period_s);
}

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
      error_probability_(analyticalPacketErrorRate(options_)),
      fading_(run_seed, streamName(link_name, "fading")),
      delay_(run_seed, streamName(link_name, "delay")) {
  if (options_.fading_doppler_hz > 0.0) {
    fading_process_.emplace(run_seed, streamName(link_name, "fading_process"));
    block_correlation_ = fadingBlockCorrelation(options_.fading_doppler_hz, options_.block_period_s);
    const double half = std::sqrt(0.5);  // CN(0, 1): each part N(0, 1/2)
    gain_ = {fading_process_->gaussian(half), fading_process_->gaussian(half)};
  }
  if (options_.loss_model == LossModel::kGilbertElliott) {
    chain_.emplace(options_.gilbert_elliott, run_seed, link_name);
  }
}

std::pair<double, double> LinkEmulator::nextCorrelatedBlock() {
  const std::complex<double> block = gain_;
  const double innovation = std::sqrt(0.5 * (1.0 - block_correlation_ * block_correlation_));
  gain_ = block_correlation_ * gain_ +
          std::complex<double>(fading_process_->gaussian(innovation), fading_process_->gaussian(innovation));
  const double phase = std::arg(block);
  return {std::norm(block), phase < 0.0 ? phase + kTwoPi : phase};
}

PacketFate LinkEmulator::transmit() {
  // Fixed draw pattern per packet; see the file comment of the header.
  // beta^2 ~ Exp(1) by inversion, so beta is Rayleigh with sigma^2 = 1/2.
  double beta_squared = -std::log1p(-fading_.uniform());
  double phase = kTwoPi * fading_.uniform();
  const double loss_draw = fading_.uniform();  // drawn even when unused
  int delay =
      static_cast<int>(delay_.uniformInt(0, options_.max_delay_slots));
  if (fading_process_) std::tie(beta_squared, phase) = nextCorrelatedBlock();

  bool dropped = false;
  switch (options_.loss_model) {
    case LossModel::kPaper:
      // Independent blocks: the paper's draw. Correlated: the deepest fades
      // (P(beta^2 < -log(1 - Pe)) = Pe for beta^2 ~ Exp(1)).
      dropped = fading_process_ ? beta_squared < -std::log1p(-error_probability_)
                                : loss_draw < error_probability_;
      break;
    case LossModel::kOutage:
      dropped = std::log1p(snr_linear_ * beta_squared) < options_.code_rate;
      break;
    case LossModel::kGilbertElliott:
      dropped = chain_->nextLost();
      break;
    case LossModel::kTrace: {
      const PacketTraceRow& row = options_.trace[trace_position_];
      trace_position_ = (trace_position_ + 1) % options_.trace.size();
      dropped = row.dropped;
      delay = row.delay_slots;
      break;
    }
  }

  ++stats_.packets;
  if (dropped) {
    ++stats_.dropped;
  } else {
    stats_.delivered_delay_sum_slots += delay;
  }
  // A trace's row is replayed as it is, its delay even on a dropped row.
  const bool keep_delay = !dropped || options_.loss_model == LossModel::kTrace;
  return PacketFate{dropped, keep_delay ? delay : 0, std::sqrt(beta_squared),
                    phase};
}

}  // namespace ugv
