#pragma once
// Two-phase incompressible Navier-Stokes solver (solver type "two_phase"): a heavy phase
// (water, grains, mixture) and air, interface captured by the volume fraction γ
// (dissertation §4.1-4.3; design brief §3).
//
// (equation numbers of the dissertation's text; docs/equations.md maps each to its function)
//   ∂γ/∂t + ∇·(γ u) = 0                                          (eq 4.7)
//   ∇·u = 0                                                       (eq 4.1)
//   ρ (∂u/∂t + ∇·(u u)) = −∇p + ∇·τ + ρ g,  τ = η (∇u + ∇uᵀ)      (eqs 4.5-4.6, F_s = 0)
//   ρ = γ ρ_heavy + (1 − γ) ρ_light,  η likewise                  (eq 4.10)
//   a granular heavy phase: η_heavy = η_eff(‖D‖ⁿ, pⁿ)              (eqs 4.17-4.20)
// p is the true pressure (gravity is a body force), as the granular rheology needs.
//
// This class keeps the state and the skeleton of a step; its parts are chosen once, at
// construction, each in its own file under solvers/two_phase/:
//   properties           gate (modules/gate)                 b_f of the gate at tⁿ⁺¹
//                        phase_properties                     ρⁿ, ηⁿ (cells), ρ_fⁿ (faces) from γⁿ
//                        granular_wall_stress (modules/)      wall-edge η of no-slip sides
//   interface_advection  vof_plic                             γⁿ⁺¹ by geometric PLIC VOF with uⁿ
//                                                             (Weymouth & Yue 2010)
//   momentum             coulomb_slip_walls (modules/)        wall caps from uⁿ, pⁿ
//                        momentum_advection (momentum_advection_form)  u* and ρ_f(γⁿ⁺¹)
//                        pressure_predictor (splitting_step)  incremental / projected only
//                        <sources> (modules/momentum_source)  explicit forces (∇·T′ of 6.3)
//                        viscous (viscous_step)               eq 4.14, implicit or explicit
//                        gate_drag (modules/gate)             no-slip on the gate's face
//                        body_forces (splitting_step)         g Δt (standard), blocked faces
//   projection           pressure_poisson (pressure_projection)  eq 4.1 for 4.5's ∇p; the porous
//   drag
//                                                             (modules/porous_drag) inside it
//   post_step            held_level (solvers/porous_medium)
// A module attaches its actions at the solver's positions (two_phase_slot); each is its own
// line in -log_view and in the run log's "time in" lines.
// Δt: Σ_d |u_d| Δt / h_d ≤ CFL (the split-VOF bound; in a porous medium also with the
// porosity-weighted Courant numbers n_f |u_d| Δt / (n_c h_d)) and Δt ≤ C_g √(h / |g|)
// (time.gravity_wave_cfl, default CFL: the grid's shortest gravity wave), and the modules'
// bounds. Boundaries: no-slip, free-slip, open atmosphere (air may enter or leave; p there is
// that of the light phase at rest, ρ_light g·(x − x_top), 0 at the top of the domain, so that
// still air at an open vertical side stays still).

#include <array>
#include <memory>
#include <vector>

#include "granflow/solvers/solver.hpp"
#include "granflow/solvers/two_phase/two_phase_module.hpp"
#include "granflow/solvers/two_phase/two_phase_state.hpp"

namespace granflow {

class MomentumAdvectionForm;
class PressureProjection;
class SplittingStep;
class ViscousStep;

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
  // BoomerAMG redid (linear/viscous_diffusion.hpp); momentum_upwind_fallbacks (vof_flux):
  // face updates that left the range of uⁿ around them and took first-order upwind.
  std::map<std::string, long long> runCounters() const override;
  void prepareOutput() override;

  // Adds a module (before attach()); the solver owns it.
  void addModule(std::unique_ptr<TwoPhaseModule> module);
  // The state the modules share (fields, face densities, blocked faces, porous medium).
  TwoPhaseState& state() { return state_; }

  // Cell ρ, η and face ρ_f from the current γ (the properties stage; public for set-ups).
  void updateProperties();
  // A fresh start (p ≡ 0): the pressure that holds the initial state against gravity. A granular
  // phase needs it from its first step on (η = μ p/‖D‖); prepare() calls it for one.
  void initialisePressure();

  // Internal blocked faces (a gate): the covered fraction b in [0, 1] of each face normal to
  // `axis` (1 = a wall). The flux through a face is scaled by its open fraction 1 − b, in the
  // predicted velocity and in the projection's coefficient. Set between steps, or by the gate.
  Field& blockedFaces(int axis) { return *state_.blocked[static_cast<std::size_t>(axis)]; }

  // Coupling hooks of the coupled mixture solver (solvers/coupled_mixture.hpp); all unset by
  // default, and then the solver is exactly the two-phase one.
  // The pore pressure acting on the heavy phase's grains, χ p_w (a cell field, Pa): a saturated
  // mixture's rheology takes p_eff = p − χ p_w, and a Coulomb-slip wall the effective normal
  // stress. Null: dry grains, whose pores hold the light phase at rest (airPorePressure). Its
  // ghosts must be fresh.
  void setPorePressure(const Field* pore_pressure) {
    state_.pore_pressure = pore_pressure ? pore_pressure : state_.air_pore_pressure.get();
  }
  // The pore pressure of dry grains: the light phase at rest, the atmosphere of the projection's
  // open sides (p = 0 at the top), evaluated at the cell centres, ghosts included; null for a
  // Newtonian heavy phase (no rheology to confine).
  const Field* airPorePressure() const { return state_.air_pore_pressure.get(); }
  // The porous medium (null without one); its fields may be rewritten between steps.
  PorousMedium* porousMedium() { return state_.porous.get(); }
  // A moving medium: the change n_c^{n+1} − n_c^n of the effective cell porosity over the
  // coming step. The projection then makes the pore fluid fill (or leave) the change,
  // ∇·(n_f u) = −Δn/Δt, and correctForPorosityChange() — called after the interface advection,
  // which must then run after the projection, with the medium of tⁿ — moves γ to the new pore
  // volume so that Σ n_c γ V stays exact (solvers/coupled_mixture.hpp). Null: a static medium.
  void setPorosityChange(const Field* change) { state_.porosity_change = change; }
  // Face fields (one per axis) that receive each step's VOF fluxes F of the heavy phase (its
  // volume through the face in the step, in cell volumes; owned faces): what the coupled
  // solver carries the packing with. Not for a porous medium. Null: not written.
  void setHeavyFluxOutput(const std::array<Field*, 3>* fluxes) { heavy_flux_output_ = fluxes; }
  void correctForPorosityChange(const Field& new_cell_porosity);

 private:
  void updateCellProperties();
  void advectInterface(const StepContext& context);
  void advectMomentum(const StepContext& context);
  void project(const StepContext& context);

  const CaseConfig& config_;
  TwoPhaseState state_;
  VolumeFractionTransport transport_;
  std::unique_ptr<PressureProjection> projection_;
  std::unique_ptr<ViscousStep> viscous_;
  std::unique_ptr<SplittingStep> splitting_;
  std::unique_ptr<MomentumAdvectionForm> advection_form_;
  std::vector<std::unique_ptr<TwoPhaseModule>> modules_;
  int last_pressure_iterations_ = 0;
  // Water-volume balance since the start of the run: volume in through the domain boundary
  // (the VOF fluxes of its faces) and added by the clipping of γ to [0, 1], in m³ (m² in 2-D).
  double boundary_inflow_ = 0.0, clipped_volume_ = 0.0;
  const std::array<Field*, 3>* heavy_flux_output_ = nullptr;
  PropertyStats last_property_stats_;
};

}  // namespace granflow
