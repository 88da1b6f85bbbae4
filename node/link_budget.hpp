// The link budget of the real-time schedule (slot_clock.hpp): how long each
// path of a slot may take, against how long its DDS hops take between these
// hosts, measured at start-up on the peer-status exchange (each status's
// arrival minus its sender's stamp, median per peer: the clocks must be
// synchronised, as real time needs anyway; processes of one host share one).
// A process judges the paths whose every hop it measured: the channel both
// links, the actuator its hop to the plant. Plain functions, no DDS.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "node/peers.hpp"

namespace ugv {

struct PathBudget {
  std::string path;     ///< "sensor_to_controller", "controller_to_actuator", "actuator_to_plant"
  double need_ms = 0;   ///< the sum of its hops' one-way times
  double allowed_ms = 0;  ///< what the schedule leaves for it
  bool fits() const { return need_ms <= allowed_ms; }
};

/// The paths of a slot this process can judge. `one_way_ms`: the median
/// one-way time from each peer's duty to this process (a duty this process
/// serves itself is 0 away); `self`: this process's duties.
/// The schedule leaves: S->C kSensorWait Ts (the sensor packet in at the
/// channel before it forwards the frame; the frame's hop to the controller
/// has kFrameWait - kSensorWait more), C->A (kActuationPoint -
/// kControlDeadline) Ts (a packet published at the controller's deadline in
/// before the actuator applies), actuator to plant (1 - kActuationPoint) Ts.
std::vector<PathBudget> linkBudget(const std::vector<Duty>& self, const std::map<Duty, double>& one_way_ms,
                                   double ts_s);

}  // namespace ugv
