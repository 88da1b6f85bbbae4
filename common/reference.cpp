#include "common/reference.hpp"

#include <cmath>

#include "common/angles.hpp"

namespace ugv {

std::optional<ReferenceKind> parseReferenceKind(std::string_view name) {
  if (name == "circle") return ReferenceKind::kCircle;
  if (name == "eight") return ReferenceKind::kEight;
  if (name == "point") return ReferenceKind::kPoint;
  return std::nullopt;
}

const char* toString(ReferenceKind kind) {
  switch (kind) {
    case ReferenceKind::kCircle: return "circle";
    case ReferenceKind::kEight: return "eight";
    case ReferenceKind::kPoint: return "point";
  }
  return "?";
}

namespace {

// Position, velocity and acceleration of the eight's path at phase rate w.
struct PathDerivatives {
  double x, y, dx, dy, ddx, ddy;
};

PathDerivatives eightDerivatives(double radius, double phi, double w) {
  // y = R sin(phi) cos(phi) = (R/2) sin(2 phi)
  return {radius * std::sin(phi),
          0.5 * radius * std::sin(2.0 * phi),
          radius * std::cos(phi) * w,
          radius * std::cos(2.0 * phi) * w,
          -radius * std::sin(phi) * w * w,
          -2.0 * radius * std::sin(2.0 * phi) * w * w};
}

}  // namespace

Pose ReferenceTrajectory::poseAt(double t) const {
  const double w = 2.0 * kPi / options_.period_s;
  const double phi = w * t;
  const double r = options_.radius_m;
  switch (options_.kind) {
    case ReferenceKind::kCircle:
      return {r * std::cos(phi), r * std::sin(phi), wrapAngle(phi + 0.5 * kPi)};
    case ReferenceKind::kEight: {
      const PathDerivatives d = eightDerivatives(r, phi, w);
      return {d.x, d.y, std::atan2(d.dy, d.dx)};
    }
    case ReferenceKind::kPoint:
      return {options_.goal.x, options_.goal.y, wrapAngle(options_.goal.theta)};
  }
  return {};
}

Input ReferenceTrajectory::inputAt(double t) const {
  const double w = 2.0 * kPi / options_.period_s;
  const double r = options_.radius_m;
  switch (options_.kind) {
    case ReferenceKind::kCircle:
      return {r * w, w};
    case ReferenceKind::kEight: {
      const PathDerivatives d = eightDerivatives(r, w * t, w);
      const double speed_sq = d.dx * d.dx + d.dy * d.dy;  // > 0: cos(phi), cos(2 phi) never vanish together
      return {std::sqrt(speed_sq), (d.dx * d.ddy - d.dy * d.ddx) / speed_sq};
    }
    case ReferenceKind::kPoint:
      return {0.0, 0.0};
  }
  return {};
}

}  // namespace ugv
