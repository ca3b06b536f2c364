// Gate law of §4.6 (eq 4.21); conventions in gate_motion.hpp.
#include "granflow/physics/gate_motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow {

namespace {
// True when the law is the acceleration-then-uniform law of eq 4.21 with a finite acceleration.
bool hasAccelerationStage(const GateMotion& motion) {
  return motion.kind == GateMotion::TwoStage && motion.t0 > 0.0;
}
}  // namespace

std::string validationError(const GateMotion& motion) {
  if (!std::isfinite(motion.start_time)) return "gate start_time must be finite";
  if (motion.kind == GateMotion::Instantaneous) return {};
  if (!std::isfinite(motion.v0) || motion.v0 < 0.0) return "gate v0 must be finite and >= 0";
  if (motion.kind == GateMotion::TwoStage && (!std::isfinite(motion.t0) || motion.t0 < 0.0))
    return "gate t0 must be finite and >= 0";
  return {};
}

double gateLipHeight(const GateMotion& motion, double t) {
  const double tau = t - motion.start_time;
  if (motion.kind == GateMotion::Instantaneous) return tau >= 0.0 ? kGateRemovedLipHeight : 0.0;
  if (tau <= 0.0) return 0.0;
  if (!hasAccelerationStage(motion)) return motion.v0 * tau;
  const double acceleration = motion.v0 / motion.t0;
  if (tau <= motion.t0) return 0.5 * acceleration * tau * tau;
  return 0.5 * acceleration * motion.t0 * motion.t0 + motion.v0 * (tau - motion.t0);
}

double gateLipVelocity(const GateMotion& motion, double t) {
  const double tau = t - motion.start_time;
  if (motion.kind == GateMotion::Instantaneous || tau < 0.0) return 0.0;
  if (!hasAccelerationStage(motion)) return tau > 0.0 ? motion.v0 : 0.0;
  if (tau <= motion.t0) return motion.v0 / motion.t0 * tau;
  return motion.v0;
}

double gateTimeToReachHeight(const GateMotion& motion, double height) {
  if (motion.kind == GateMotion::Instantaneous || height <= 0.0) return motion.start_time;
  if (motion.v0 <= 0.0) return std::numeric_limits<double>::infinity();
  if (!hasAccelerationStage(motion)) return motion.start_time + height / motion.v0;
  const double acceleration = motion.v0 / motion.t0;
  const double end_of_acceleration = 0.5 * acceleration * motion.t0 * motion.t0;
  if (height <= end_of_acceleration)
    return motion.start_time + std::sqrt(2.0 * height / acceleration);
  return motion.start_time + motion.t0 + (height - end_of_acceleration) / motion.v0;
}

double coveredFraction(double lip, double face_low, double face_high) {
  if (std::isnan(lip) || std::isnan(face_low) || std::isnan(face_high))
    return std::numeric_limits<double>::quiet_NaN();
  const double low = std::min(face_low, face_high);
  const double high = std::max(face_low, face_high);
  if (high == low) return lip <= low ? 1.0 : 0.0;
  const double covered = (high - std::max(lip, low)) / (high - low);
  return std::clamp(covered, 0.0, 1.0);
}

}  // namespace granflow
