#pragma once
// Two-phase incompressible Navier-Stokes solver (solver type "two_phase"): a heavy phase
// (water, grains, mixture) and air, interface captured by the volume fraction γ
// (dissertation §4.1-4.3; design brief §3).
//
//   ∂γ/∂t + ∇·(γ u) = 0                                          (eq 4.8)
//   ∇·u = 0                                                       (eq 4.9)
//   ρ (∂u/∂t + ∇·(u u)) = −∇p + ∇·(η (∇u + ∇uᵀ)) + ρ g             (eq 4.10)
//   ρ = γ ρ_heavy + (1 − γ) ρ_light,  η likewise                  (eqs 4.5-4.6)
//   a granular heavy phase: η_heavy = η_eff(‖D‖ⁿ, pⁿ)              (eqs 4.16-4.20; first wiring,
//                            not yet validated: issue 4)
// p is the true pressure (gravity is a body force), as the granular rheology needs.
//
// One step from (γⁿ, uⁿ, pⁿ), in the stages of the pipeline:
//   properties           ρⁿ, ηⁿ at cell centres and ρ_fⁿ at faces from γⁿ
//   interface_advection  γⁿ⁺¹ by geometric PLIC VOF with uⁿ (Weymouth & Yue 2010: conserves
//                        volume to round-off and keeps 0 ≤ γ ≤ 1)
//   momentum             u* = uⁿ + Δt (−∇·(uⁿuⁿ) + g)      explicit, van Leer TVD fluxes
//                        (solver.momentum_advection: consistent carries the upwind face density
//                        with them, vof_flux the interface_advection's own face mass fluxes,
//                        numerics/momentum_advection.hpp)
//                        ρ_f from γⁿ⁺¹ at faces (arithmetic mean of the two cells' γ)
//                        ρ_f (u** − u*)/Δt = ∇·(ηⁿ ∇u**) + ∇·(ηⁿ (∇u*)ᵀ)  implicit (eq 4.14),
//                        or all explicit when Δt η/(ρ h²) is tiny (water, air: no solve)
//   projection           ∇·(Δt/ρ_f ∇pⁿ⁺¹) = ∇·u**,  uⁿ⁺¹ = u** − Δt/ρ_f ∇pⁿ⁺¹
//                        (in a porous medium with the implicit sink: solvers/porous_medium.hpp)
// solver.pressure_splitting: incremental instead puts Δt (g − ∇pⁿ/ρ_f) into u* before the viscous
// step (implicit part only: the explicit transposed stress would need a solenoidal u*) and solves
// the projection for δp = pⁿ⁺¹ − pⁿ: weight that no pressure balances meets the wall and yield
// stresses in the same step (a heap or a Coulomb-held layer at rest stays exactly at rest).
// solver.pressure_splitting: projected (the default for a non-Newtonian heavy phase) adds g Δt to
// u* and projects it (a full solve for p) before the viscous step, which so acts on a solenoidal
// u* that carries the weight, transposed stress included; the projection stage then solves for
// δp. Weight and yield stress meet in the same step as with incremental, and the granular
// results converge in Δt (docs/case-format.md, solver).
// Δt: Σ_d |u_d| Δt / h_d ≤ CFL (the split-VOF bound; in a porous medium also with the
// porosity-weighted Courant numbers n_f |u_d| Δt / (n_c h_d)) and Δt ≤ C_g √(h / |g|)
// (time.gravity_wave_cfl, default CFL: the grid's shortest gravity wave). Boundaries: no-slip,
// free-slip, open atmosphere (air may enter or leave; p there is that of the light phase at rest,
// ρ_light g·(x − x_top), 0 at the top of the domain, so that still air at an open vertical side
// stays still).

#include <array>
#include <memory>
#include <vector>

#include "granflow/linear/pressure_poisson.hpp"
#include "granflow/linear/viscous_diffusion.hpp"
#include "granflow/numerics/velocity_boundaries.hpp"
#include "granflow/solvers/phase_transport.hpp"
#include "granflow/solvers/solver.hpp"

namespace granflow {

class PorousMedium;  // solvers/porous_medium.hpp

class TwoPhaseSolver : public Solver {
 public:
  // `options_prefix` goes before the linear solvers' PETSc prefixes ns_ and viscous_ (a second
  // instance in one run: the coupled solver's water is water_ns_, water_viscous_).
  TwoPhaseSolver(const CaseConfig& config, FieldSet& fields,
                 const std::string& options_prefix = "");
  ~TwoPhaseSolver() override;

  std::string type() const override { return "two_phase"; }
  void attach(StagePipeline& pipeline) override;
  void prepare(double time) override;
  double stableDt(double cfl) const override;
  std::vector<std::string> stateFields() const override;
  std::vector<std::string> outputFields() const override { return outputFieldsFor(config_); }
  // The same from the case alone, without building a solver (granflow check).
  static std::vector<std::string> outputFieldsFor(const CaseConfig& config);
  std::optional<double> monitor(const std::string& name) const override;
  // viscous_multigrid_fallbacks: implicit viscous solves the structured V-cycle failed and
  // BoomerAMG redid (numerics/viscous_diffusion.hpp); momentum_upwind_fallbacks: face updates of
  // the flux-consistent momentum advection that left the range of uⁿ around them with van Leer
  // and took the first-order upwind one (numerics/momentum_advection.hpp).
  std::map<std::string, long long> runCounters() const override;
  void prepareOutput() override;

  // The stages, public so that a user's program can drive them one by one.
  void updateProperties();  // cell ρ, η and face ρ_f from the current γ
  void updateCellProperties();
  void advectInterface(const StepContext& context);
  void advanceMomentum(const StepContext& context);
  void project(const StepContext& context);

  // Internal blocked faces (a gate): the covered fraction b in [0, 1] of each face normal to
  // `axis` (1 = a wall). The flux through a face is scaled by its open fraction 1 − b, in the
  // predicted velocity and in the projection's coefficient. Set between steps, or by the case's
  // gate (updateGate) at every step.
  Field& blockedFaces(int axis) { return *blocked_[static_cast<std::size_t>(axis)]; }
  // The case's gate at time t: covered fractions of its faces from the lip height (eq 4.21).
  void updateGate(double time);
  void refreshVelocityGhosts();
  // A fresh start (p ≡ 0): the pressure that holds the initial state against gravity. A granular
  // phase needs it from its first step on (η = μ p/‖D‖); prepare() calls it for one.
  void initialisePressure();

  // Coupling hooks of the coupled mixture solver (solvers/coupled_mixture.hpp); all unset by
  // default, and then the solver is exactly the two-phase one.
  // The pore pressure acting on the heavy phase's grains, χ p_w (a cell field, Pa): a saturated
  // mixture's rheology takes p_eff = p − χ p_w, and a Coulomb-slip wall the effective normal
  // stress. Null: dry grains, whose pores hold the light phase at rest (airPorePressure). Its
  // ghosts must be fresh.
  void setPorePressure(const Field* pore_pressure) {
    pore_pressure_ = pore_pressure ? pore_pressure : air_pore_pressure_.get();
  }
  // The pore pressure of dry grains: the light phase at rest, the atmosphere of the projection's
  // open sides (p = 0 at the top), evaluated at the cell centres, ghosts included; null for a
  // Newtonian heavy phase (no rheology to confine).
  const Field* airPorePressure() const { return air_pore_pressure_.get(); }
  // An explicit force per unit volume on the faces of every axis (N/m³; the divergence of the
  // diffusion stress), added to the predictor before the viscous step. Null entries: none.
  void setMomentumSource(const std::array<const Field*, 3>& source) { momentum_source_ = source; }
  // The porous medium (null without one); its fields may be rewritten between steps.
  PorousMedium* porousMedium() { return porous_.get(); }
  // A moving medium: the change n_c^{n+1} − n_c^n of the effective cell porosity over the
  // coming step. The projection then makes the pore fluid fill (or leave) the change,
  // ∇·(n_f u) = −Δn/Δt, and correctForPorosityChange() — called after advectInterface, which must
  // then run after the projection, with the medium of tⁿ — moves γ to the new pore volume so
  // that Σ n_c γ V stays exact (solvers/coupled_mixture.hpp). Null: a static medium.
  void setPorosityChange(const Field* change) { porosity_change_ = change; }
  void correctForPorosityChange(const Field& new_cell_porosity);

 private:
  Field& velocity(int axis) { return fields_.get(velocityFieldName(axis, grid_.dimension())); }
  using FaceFields = std::array<std::unique_ptr<Field>, 3>;
  // ρ_f from γ at every face: the arithmetic mean of the two cells' γ through the mixture rule.
  void computeFaceDensities(FaceFields& target);
  // ρ_f (u** − u*)/Δt = ∇·(η (∇u + ∇uᵀ)): explicit when the diffusion number is far below
  // forward Euler's bound (≤ kExplicitViscosityLimit), else the implicit solve.
  void applyViscosity(double dt);
  // No-slip on the gate's upstream face: the vertical velocity of the cells touching it relaxes
  // implicitly to the lip's velocity through the wall shear η (v_gate − w)/(h/2).
  void applyGateDrag(double dt);
  // Coulomb-slip sides: the wall-edge viscosity caps μ_w p⁺ / (|u_t − g_t Δt|/(h/2)) from uⁿ
  // and pⁿ (physics/bed_friction.hpp), for the implicit solve.
  void updateWallFriction(double dt);
  bool hasWallFriction() const;
  // No-slip sides under a granular heavy phase (solver.granular_wall_stress: wall): the wall-edge
  // viscosity of every tangential face next to them from the stress at the wall itself, the
  // grains' normal stress on it, from uⁿ, pⁿ and γ (physics/wall_stress.hpp). Coulomb-slip
  // sides keep their own cap (updateWallFriction) on the cells' wall viscosity.
  void updateWallViscosity();
  // u ← (1 − b) u on every partly or fully blocked face.
  void applyBlockedFaces();
  // β_f = (1 − b_f) Δt / ρ_f of the projection (and of the predictor's −Δt ∇pⁿ/ρ_f).
  void updateProjectionCoefficients(double dt);
  static constexpr double kExplicitViscosityLimit = 0.1;

  const CaseConfig& config_;
  FieldSet& fields_;
  const Grid& grid_;
  VelocityBoundaries boundaries_;
  PhasePair phases_;
  VolumeFractionTransport transport_;
  std::array<double, 3> gravity_{0, 0, 0};
  // ρ_f of γⁿ⁺¹ (viscous step, projection) and of γⁿ (mass-consistent momentum advection).
  FaceFields face_density_, old_face_density_, mass_divergence_, beta_, advection_, blocked_;
  // The flux-consistent momentum advection (momentum_advection: vof_flux without a porous
  // medium): the face mass fluxes of this step's VOF sweeps (numerics/momentum_advection.hpp) and
  // the step they belong to. Both mass-carrying forms (consistent, vof_flux; no porous medium)
  // keep the transported density ρ_new of the last step (`transported_density_stored_` once they
  // have), for the monitor face_density_mismatch.
  FaceFields face_mass_flux_, transported_density_, upwind_advection_;
  long long face_mass_flux_step_ = -1;
  long long advection_fallbacks_ = 0;  // faces where u* fell back to first-order upwind
  bool transported_density_stored_ = false;
  bool fluxConsistent() const;
  // m_b = ρ_light u_b + (ρ_heavy − ρ_light) F_b h_b / Δt from the F the sweeps left in
  // face_mass_flux_, ghosts filled.
  void finishFaceMassFluxes(double dt);
  // Largest |ρ_new − ρ_f(γⁿ⁺¹)| / ρ_max over the interior faces (ρ_new in transported_density_,
  // ρ_f(γⁿ⁺¹) in face_density_, both of the last step); collective, computed only when the
  // monitor is asked for (round-off with vof_flux).
  double faceDensityMismatch() const;
  FaceFields transport_divergence_;  // porous media only: D of the momentum advection
  std::unique_ptr<Field> divergence_, pressure_increment_;
  std::unique_ptr<Field> inverse_viscosity_;  // 1/η with ghosts, for the explicit viscous force
  bool incremental_ = false;                  // solver.pressure_splitting: incremental
  bool projected_ = false;                    // solver.pressure_splitting: projected
  // incremental and projected add g Δt before the viscous step (standard: after it).
  bool gravityBeforeViscous() const { return incremental_ || projected_; }
  // The projection: ∇·(β ∇p) = ∇·u*, u = u* − β ∇p, for p itself or (increment) for pⁿ⁺¹ − p.
  int solveProjection(double dt, bool increment);
  void addGravity(double dt);       // u += g Δt on every face, wall-normal components kept 0
  AtmosphericPressure atmosphere_;  // p beyond open sides: hydrostatic in the light phase
  std::unique_ptr<PressurePoisson> pressure_solver_;
  std::unique_ptr<ViscousDiffusion> viscous_solver_;
  int last_pressure_iterations_ = 0, last_viscous_iterations_ = 0;
  int predictor_pressure_iterations_ = 0;  // projected: the predictor's projection this step
  // Water-volume balance since the start of the run: volume in through the domain boundary
  // (the VOF fluxes of its faces) and added by the clipping of γ to [0, 1], in m³ (m² in 2-D).
  double boundary_inflow_ = 0.0, clipped_volume_ = 0.0;
  double last_diffusion_number_ = 0.0;
  PropertyStats last_property_stats_;
  // Per side, per tangential axis: the cap fields of a Coulomb-slip wall (else null).
  std::array<FaceFields, 6> wall_viscosity_cap_;
  // Per side, per tangential axis: the wall-edge viscosity of a no-slip side (updateWallViscosity;
  // else null).
  std::array<FaceFields, 6> wall_viscosity_;
  bool hasWallViscosity() const;
  // The gate (config_.gate): index of its x-face, lip height above the bed and lip speed.
  int gate_face_ = -1;
  double gate_lip_ = 0.0, gate_lip_velocity_ = 0.0;
  // Porous media (issue 5): the implicit Darcy-Forchheimer sink; null without a porous section.
  std::unique_ptr<PorousMedium> porous_;
  void applyPorousDrag(double dt);
  std::unique_ptr<Field> air_pore_pressure_;
  const Field* pore_pressure_ = nullptr;  // air_pore_pressure_ unless setPorePressure
  std::array<const Field*, 3> momentum_source_{nullptr, nullptr, nullptr};
  const Field* porosity_change_ = nullptr;
};

}  // namespace granflow
