#include "node/link_budget.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "node/slot_clock.hpp"

namespace ugv {

std::vector<PathBudget> linkBudget(const std::vector<Duty>& self, const std::map<Duty, double>& one_way_ms,
                                   double ts_s) {
  struct Path {
    const char* name;
    std::vector<std::pair<Duty, Duty>> hops;  ///< producer, consumer
    double fraction;                          ///< of Ts
  };
  static const Path paths[] = {
      {"sensor_to_controller", {{Duty::kSensor, Duty::kS2cLink}, {Duty::kS2cLink, Duty::kController}}, kSensorWait},
      {"controller_to_actuator",
       {{Duty::kController, Duty::kC2aLink}, {Duty::kC2aLink, Duty::kActuator}},
       kActuationPoint - kControlDeadline},
      {"actuator_to_plant", {{Duty::kActuator, Duty::kSensor}}, 1.0 - kActuationPoint}};
  const auto own = [&](Duty duty) { return std::find(self.begin(), self.end(), duty) != self.end(); };
  // One hop's time: 0 inside this process, the peer's measured time when
  // this process is one end, unknown otherwise.
  const auto hop = [&](Duty a, Duty b) -> std::optional<double> {
    if (own(a) && own(b)) return 0.0;
    const Duty far = own(a) ? b : a;
    if (!own(a) && !own(b)) return std::nullopt;
    const auto it = one_way_ms.find(far);
    return it == one_way_ms.end() ? std::nullopt : std::optional<double>(it->second);
  };
  std::vector<PathBudget> budgets;
  for (const Path& path : paths) {
    PathBudget budget{path.name, 0.0, path.fraction * ts_s * 1e3};
    bool known = true;
    for (const auto& [a, b] : path.hops) {
      const std::optional<double> ms = hop(a, b);
      known = known && ms.has_value();
      budget.need_ms += ms.value_or(0.0);
    }
    if (known) budgets.push_back(budget);
  }
  return budgets;
}

}  // namespace ugv
