// Reference trajectories of the paper's three experiments.
//
// A reference gives, for any time t >= 0, the desired pose and the feed-forward
// input that would keep an undisturbed unicycle on it. The MPC and the
// baselines read it ahead of time over their horizon; the metrics read it at
// each slot. With phase phi(t) = 2 pi t / period_s:
//   circle: x = R cos phi,  y = R sin phi            (heading phi + pi/2)
//   eight:  x = R sin phi,  y = R sin phi cos phi    (heading along the tangent)
//   point:  the constant goal pose, zero input.
// Value type: copy freely.
#pragma once

#include <optional>
#include <string_view>

#include "common/types.hpp"

namespace ugv {

enum class ReferenceKind { kCircle, kEight, kPoint };

std::optional<ReferenceKind> parseReferenceKind(std::string_view name);
const char* toString(ReferenceKind kind);

struct ReferenceOptions {
  ReferenceKind kind = ReferenceKind::kCircle;
  /// Circle radius / eight amplitude, metres. Paper: 5.
  double radius_m = 5.0;
  /// Time for one full lap of the phase, seconds. Paper: T_sim = 50.
  double period_s = 50.0;
  /// Goal pose for kPoint. Paper: (1.5, 1.5, 0).
  Pose goal{1.5, 1.5, 0.0};
};

class ReferenceTrajectory {
 public:
  explicit ReferenceTrajectory(const ReferenceOptions& options) : options_(options) {}

  /// Desired pose at time t (s). The heading is wrapped to (-pi, pi].
  Pose poseAt(double t) const;
  /// Feed-forward input (v, omega) at time t (s).
  Input inputAt(double t) const;

  const ReferenceOptions& options() const { return options_; }

 private:
  ReferenceOptions options_;
};

}  // namespace ugv
