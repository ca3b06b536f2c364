#pragma once
// Equations of Pophet (2019) here (docs/equations.md), one a line, and what implements them:
//   eq 4.21  lip height y(t) of the two-stage gate law    gateLipHeight (gateLipVelocity: dy/dt,
//                                                          gateTimeToReachHeight: its inverse)
// Motion of the gate that releases the column (dissertation §4.6, eq 4.21, Table 4.2), pure
// functions. The gate is a thin vertical wall whose lower edge (the lip) rises from the bed; with
// τ = t − start_time (s), the lip height above the bed y (m) is
//   y(τ) = ½ a τ²                   τ ≤ t0      (acceleration stage)             (4.21)
//   y(τ) = ½ a t0² + v0 (τ − t0)    τ > t0      (uniform stage),  a = v0/t0 (m/s²)
// and y = 0 before the start. t0 = 0.013 s fits Rébillout et al.; v0 = 1.5, 3, 5, 9 m/s
// (Table 4.2). t0 = 0 is uniform speed from the start (Mangeney et al.: v0 = 2.3 m/s); the runs
// "without the gate" are an instantaneous removal at start_time.
// A gate face cell is blocked over the part of its vertical span above the lip (coveredFraction).

#include <string>

namespace granflow {

// Lip height of a removed gate (Instantaneous, after the start), m: finite so that it can be
// written to outputs and differenced without inf/NaN, and far above any domain.
inline constexpr double kGateRemovedLipHeight = 1e30;

struct GateMotion {
  enum Kind { TwoStage, UniformSpeed, Instantaneous };
  Kind kind = TwoStage;
  double t0 = 0.0;          // duration of the acceleration stage, s (TwoStage only; 0 → uniform)
  double v0 = 0.0;          // speed of the uniform stage, m/s (not used by Instantaneous)
  double start_time = 0.0;  // time the gate starts to move, s
};

// Empty if valid, else a message naming the field (t0 ≥ 0, v0 ≥ 0, all finite).
std::string validationError(const GateMotion& motion);

// Height of the lower edge above the bed at time t, m (eq 4.21). 0 before start_time;
// Instantaneous: kGateRemovedLipHeight from start_time on (t ≥ start_time).
double gateLipHeight(const GateMotion& motion, double t);

// dy/dt at time t, m/s: a τ in the acceleration stage, v0 after (continuous at t0), 0 before the
// start. Instantaneous: 0 (the removal is a jump; the gate is gone, its face has no speed).
double gateLipVelocity(const GateMotion& motion, double t);

// First time at which the lip reaches `height` (m) above the bed, s: the inverse of gateLipHeight
// (start_time for height ≤ 0 or Instantaneous; +inf if v0 = 0 and height > 0).
double gateTimeToReachHeight(const GateMotion& motion, double height);

// Fraction of the vertical face span [face_low, face_high] (m, either order) still covered by a
// gate whose lower edge is at `lip` (the gate covers from the lip upward), clamped to [0, 1].
// A degenerate span (face_low = face_high) is covered (1) iff lip ≤ face_low. NaN in → NaN out.
double coveredFraction(double lip, double face_low, double face_high);

}  // namespace granflow
