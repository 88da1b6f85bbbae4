#include "channel/packet_error_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ugv {
namespace {

void checkSnrAndRate(double snr_linear, double code_rate) {
  // !(x > 0) also rejects NaN.
  if (!(snr_linear > 0.0)) {
    throw std::invalid_argument("SNR must be > 0 (linear)");
  }
  if (!(code_rate > 0.0) || !std::isfinite(code_rate)) {
    throw std::invalid_argument("code rate must be finite and > 0");
  }
}

}  // namespace

std::optional<LossModel> parseLossModel(std::string_view name) {
  if (name == "paper") return LossModel::kPaper;
  if (name == "outage") return LossModel::kOutage;
  if (name == "gilbert_elliott") return LossModel::kGilbertElliott;
  if (name == "trace") return LossModel::kTrace;
  return std::nullopt;
}

const char* toString(LossModel model) {
  switch (model) {
    case LossModel::kPaper:
      return "paper";
    case LossModel::kOutage:
      return "outage";
    case LossModel::kGilbertElliott:
      return "gilbert_elliott";
    case LossModel::kTrace:
      return "trace";
  }
  // Reached only for a value cast from an integer outside the enumerators.
  return "invalid";
}

double dbToLinear(double db) { return std::pow(10.0, db / 10.0); }

double paperPacketErrorProbability(double snr_linear, int block_length,
                                   double code_rate) {
  checkSnrAndRate(snr_linear, code_rate);
  if (block_length < 1) {
    throw std::invalid_argument("block length must be >= 1");
  }
  const double gamma = snr_linear;
  const double L = static_cast<double>(block_length);
  const double eR = std::exp(code_rate);
  const double a = (-eR - 1.0) / gamma;  // printed sign; see header
  const double exp_a = std::exp(a);

  const double p0 = 1.0 - exp_a;
  const double phi = (-eR / (2.0 * gamma)) * exp_a;
  // Real part of log(1 / sqrt(z)) for z of either sign; see header.
  const double z = 2.0 - std::exp(1.0) * (1.0 - std::exp(-2.0 * code_rate));
  const double log_inv_sqrt_z = -0.5 * std::log(std::abs(z));
  const double phi0 = (eR / gamma) * exp_a * (2.0 - a + log_inv_sqrt_z);

  const double pe = p0 + std::log(L) / L * phi * std::log(code_rate) + phi0 / L;
  return std::clamp(pe, 0.0, 1.0);
}

double outageProbability(double snr_linear, double code_rate) {
  checkSnrAndRate(snr_linear, code_rate);
  // -expm1(-x) = 1 - exp(-x) without cancellation at high SNR.
  return -std::expm1(-std::expm1(code_rate) / snr_linear);
}

}  // namespace ugv
