#pragma once
// The state one two-phase solver shares with the parts of its step (two_phase_solver.hpp): the
// momentum-advection form, the pressure splitting, the viscous step, the projection and the
// modules (gate, wall models, sources). Fields that are state live in the FieldSet (gamma,
// pressure, velocity_*); the face fields here are rebuilt every step.
//
//   ρ_f = ρ(γ_f), γ_f the mean of the two cells' γ                 (eq 4.10 at the faces)
//   β_f = (1 − b_f) Δt / ρ_f                                        (the projection's coefficient;
//                                                                    b_f the blocked fraction)

#include <array>
#include <memory>

#include "granflow/core/field_set.hpp"
#include "granflow/core/stage_pipeline.hpp"
#include "granflow/numerics/projection.hpp"
#include "granflow/numerics/velocity_boundaries.hpp"
#include "granflow/solvers/phase_transport.hpp"

namespace granflow {

class PorousMedium;  // solvers/porous_medium.hpp

using FaceFields = std::array<std::unique_ptr<Field>, 3>;

// Where the actions of a two-phase step sit within their stage (StagePipeline::add's `order`):
// a module that attaches at one of these runs between the solver's own actions around it.
namespace two_phase_slot {
// properties
inline constexpr int kInternalWalls = 10;    // blocked faces of this step (the gate)
inline constexpr int kPhaseProperties = 20;  // ρ, η, ρ_f from γⁿ
inline constexpr int kWallViscosity = 30;    // wall-edge viscosities from the new η
// momentum
inline constexpr int kWallCaps = 10;    // wall models from uⁿ, pⁿ (Coulomb slip)
inline constexpr int kAdvection = 20;   // u* from the momentum advection
inline constexpr int kPredictor = 30;   // the pressure splitting's predictor
inline constexpr int kSources = 40;     // explicit forces per unit volume
inline constexpr int kViscous = 50;     // the viscous step
inline constexpr int kWallDrag = 60;    // implicit drags of internal walls (the gate)
inline constexpr int kBodyForces = 70;  // gravity (if after the viscous step), blocked faces
}  // namespace two_phase_slot

struct TwoPhaseState {
  TwoPhaseState(const CaseConfig& config, FieldSet& fields);
  ~TwoPhaseState();

  const CaseConfig& config;
  FieldSet& fields;
  const Grid& grid;
  VelocityBoundaries boundaries;
  // The sides the strain rate sees: a Coulomb-slip wall's slip is a jump at the wall, not a
  // shear of the material beside it, so such a side counts as free slip there.
  VelocityBoundaries strain_rate_boundaries;
  bool strain_rate_sees_other_walls = false;
  PhasePair phases;
  std::array<double, 3> gravity{0, 0, 0};
  AtmosphericPressure atmosphere;  // p beyond open sides: hydrostatic in the light phase
  // ρ_f of γⁿ⁺¹ (viscous step, projection) and of γⁿ (mass-consistent momentum advection).
  FaceFields face_density, old_face_density;
  FaceFields beta;     // the projection's β_f
  FaceFields blocked;  // covered fraction b_f of internal blocked faces (the gate), 1 = wall
  FaceFields scratch;  // per-step work space (advection terms, explicit viscous force)
  // The pore pressure acting on the grains of a granular heavy phase: the light phase at rest
  // (dry grains, air_pore_pressure) unless the coupled solver sets χ p_w. Null: Newtonian.
  std::unique_ptr<Field> air_pore_pressure;
  const Field* pore_pressure = nullptr;
  std::unique_ptr<PorousMedium> porous;  // null without a porous medium
  // A moving medium: n_c^{n+1} − n_c^n over the coming step (coupled solver), else null.
  const Field* porosity_change = nullptr;
  // A wall model that lives in the implicit viscous operator only (Coulomb caps, wall-edge
  // viscosities) rules out the explicit viscous step.
  bool implicit_viscosity_required = false;

  Field& velocity(int axis) { return fields.get(velocityFieldName(axis, grid.dimension())); }
  std::array<Field*, 3> velocities();
  std::array<const Field*, 3> faceFields(const FaceFields& set) const;
  std::array<Field*, 3> writableFaceFields(FaceFields& set);
  void refreshVelocityGhosts();
  void enforceWallNormalVelocity(int axis);
  // ρ_f from γ at every face: the arithmetic mean of the two cells' γ through the mixture rule.
  void computeFaceDensities(FaceFields& target);
  void applyBlockedFaces();                      // u ← (1 − b) u on every face
  void addGravity(double dt);                    // u += g Δt, wall-normal components kept 0
  void updateProjectionCoefficients(double dt);  // β_f = (1 − b_f) Δt / ρ_f
};

}  // namespace granflow
