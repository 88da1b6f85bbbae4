#include "controller/estimation/expected_input.hpp"

#include <algorithm>
#include <cmath>

namespace ugv {

std::vector<double> actuationLagProbabilities(double loss_probability, int max_delay_slots, int lags) {
  std::vector<double> w(static_cast<std::size_t>(std::max(lags, 1)));
  double none_fresher = 1.0;  // prod_{i<j} (1 - a_i)
  double total = 0.0;
  for (std::size_t j = 0; j < w.size(); ++j) {
    const double in_time = std::min<double>(static_cast<double>(j) + 1.0, max_delay_slots + 1.0) /
                           (max_delay_slots + 1.0);
    const double arrived = (1.0 - loss_probability) * in_time;
    w[j] = arrived * none_fresher;
    none_fresher *= 1.0 - arrived;
    total += w[j];
  }
  w.back() += std::max(0.0, 1.0 - total);
  return w;
}

ExpectedInput expectedInput(const std::vector<double>& probabilities, const std::vector<Input>& candidates) {
  // Summed as offsets from candidate 0, so that candidates that agree give
  // exactly that input and no spread.
  ExpectedInput out;
  out.mean = candidates.front();
  for (std::size_t j = 1; j < candidates.size(); ++j) {
    out.mean.v += probabilities[j] * (candidates[j].v - candidates.front().v);
    out.mean.omega += probabilities[j] * (candidates[j].omega - candidates.front().omega);
  }
  for (std::size_t j = 0; j < candidates.size(); ++j) {
    out.variance(0) += probabilities[j] * std::pow(candidates[j].v - out.mean.v, 2);
    out.variance(1) += probabilities[j] * std::pow(candidates[j].omega - out.mean.omega, 2);
  }
  return out;
}

}  // namespace ugv
