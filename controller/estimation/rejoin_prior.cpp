#include "controller/estimation/rejoin_prior.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ugv {

namespace {

constexpr const char* kTag = "plan_checkpoint";

void put(std::string& out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, " %.17g", value);
  out += buffer;
}

}  // namespace

std::string formatPlanCheckpoint(const PlanCheckpoint& checkpoint) {
  std::string out = kTag;
  out += " " + std::to_string(checkpoint.run_id) + " " + std::to_string(checkpoint.slot);
  put(out, checkpoint.estimate.x);
  put(out, checkpoint.estimate.y);
  put(out, checkpoint.estimate.theta);
  for (double c : checkpoint.covariance) put(out, c);
  out += " " + std::to_string(checkpoint.plan.size());
  for (const Input& u : checkpoint.plan) {
    put(out, u.v);
    put(out, u.omega);
  }
  return out + " end\n";
}

std::optional<PlanCheckpoint> parsePlanCheckpoint(const std::string& text) {
  std::istringstream in(text);
  std::string tag;
  PlanCheckpoint c;
  std::size_t count = 0;
  if (!(in >> tag) || tag != kTag || !(in >> c.run_id >> c.slot) || c.slot < 0) return std::nullopt;
  if (!(in >> c.estimate.x >> c.estimate.y >> c.estimate.theta)) return std::nullopt;
  for (double& value : c.covariance) {
    if (!(in >> value)) return std::nullopt;
  }
  if (!(in >> count) || count > 100000) return std::nullopt;
  c.plan.resize(count);
  for (Input& u : c.plan) {
    if (!(in >> u.v >> u.omega) || !std::isfinite(u.v) || !std::isfinite(u.omega)) return std::nullopt;
  }
  std::string end, rest;
  if (!(in >> end) || end != "end" || (in >> rest)) return std::nullopt;
  if (!std::isfinite(c.estimate.x) || !std::isfinite(c.estimate.y) || !std::isfinite(c.estimate.theta)) {
    return std::nullopt;
  }
  for (double value : c.covariance) {
    if (!std::isfinite(value)) return std::nullopt;
  }
  for (int i = 0; i < 3; ++i) {
    if (c.covariance[4 * i] < 0.0) return std::nullopt;
  }
  return c;
}

std::optional<InformedPrior> carryForward(const PlanCheckpoint& checkpoint, Slot join_slot, const EkfOptions& ekf) {
  if (join_slot <= checkpoint.slot) return std::nullopt;
  EkfOptions from = ekf;
  from.initial_pose = checkpoint.estimate;
  for (int i = 0; i < 3; ++i) from.initial_std[i] = std::sqrt(checkpoint.covariance[4 * i]);
  Ekf filter(from);
  for (Slot k = checkpoint.slot; k < join_slot; ++k) {
    const auto element = static_cast<std::size_t>(k - checkpoint.slot);
    const Input u = element < checkpoint.plan.size() ? checkpoint.plan[element] : Input{};
    filter.predict(u);
  }
  InformedPrior prior{filter.estimate(), {}};
  for (int i = 0; i < 3; ++i) prior.std[i] = std::sqrt(filter.covariance()(i, i));
  const bool finite = std::isfinite(prior.pose.x) && std::isfinite(prior.pose.y) && std::isfinite(prior.pose.theta) &&
                      std::isfinite(prior.std[0]) && std::isfinite(prior.std[1]) && std::isfinite(prior.std[2]);
  if (!finite) return std::nullopt;
  return prior;
}

}  // namespace ugv
