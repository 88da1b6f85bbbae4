#include "channel/gilbert_elliott.hpp"

#include <stdexcept>
#include <string>

namespace ugv {
namespace {

const GilbertElliottOptions& validated(const GilbertElliottOptions& o) {
  for (double p : {o.p_good_to_bad, o.p_bad_to_good, o.loss_good, o.loss_bad}) {
    if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("GilbertElliottOptions: probabilities must be in [0, 1]");
  }
  if (!(o.p_good_to_bad + o.p_bad_to_good > 0.0)) {
    throw std::invalid_argument("GilbertElliottOptions: p_good_to_bad + p_bad_to_good must be > 0");
  }
  return o;
}

}  // namespace

double GilbertElliottOptions::stationaryBadProbability() const {
  return p_good_to_bad / (p_good_to_bad + p_bad_to_good);
}

double GilbertElliottOptions::lossRate() const {
  const double bad = stationaryBadProbability();
  return (1.0 - bad) * loss_good + bad * loss_bad;
}

double GilbertElliottOptions::consecutiveLossProbability() const {
  // sum over (s, s') of pi_s l_s P(s -> s') l_s'.
  const double bad = stationaryBadProbability(), good = 1.0 - bad;
  return good * loss_good * ((1.0 - p_good_to_bad) * loss_good + p_good_to_bad * loss_bad) +
         bad * loss_bad * (p_bad_to_good * loss_good + (1.0 - p_bad_to_good) * loss_bad);
}

double GilbertElliottOptions::meanBurstLength() const {
  const double loss = lossRate();
  if (loss == 0.0) return 0.0;
  return loss / (loss - consecutiveLossProbability());
}

GilbertElliottChain::GilbertElliottChain(const GilbertElliottOptions& options, std::uint64_t run_seed,
                                         std::string_view link_name)
    : options_(validated(options)), stream_(run_seed, "channel." + std::string(link_name) + ".gilbert_elliott") {
  bad_ = stream_.uniform() < options_.stationaryBadProbability();
}

bool GilbertElliottChain::nextLost() {
  const bool lost = stream_.uniform() < (bad_ ? options_.loss_bad : options_.loss_good);
  const double move = stream_.uniform();
  bad_ = bad_ ? !(move < options_.p_bad_to_good) : move < options_.p_good_to_bad;
  return lost;
}

}  // namespace ugv
