#pragma once
// Coupled mixture-porous solver (solver type "coupled_mixture"): saturated granular dam breaks,
// the porousMixtureInterFoam of the dissertation (chapter 6, eqs 6.1-6.12, Fig 6.3).
//
// Two flows on one grid, each a TwoPhaseSolver with its own fields:
//   mixture  grains + water as the heavy phase against air (eqs 6.1-6.2), in the driver's
//            FieldSet (gamma, velocity_*, pressure: the run's main fields), with the saturated
//            mixture rheology η = (c + μ p_eff⁺)/‖D‖ + k ‖D‖^(n−1) (physics/rheology.hpp, 6.7)
//            on the effective pressure p_eff = p − χ p_w, χ = S (Bishop; Terzaghi when
//            saturated), plus the force ∇·T′ of the diffusion stress (6.3), explicit;
//   water    the pore water against air (eqs 6.10-6.12) in a FieldSet of its own, through the
//            grains as a porous medium (solvers/porous_medium.hpp, Wang et al.'s intrinsic
//            velocity u_w): mask = the mixture's γ, porosity and permeability from the mixture
//            speed (at rest / moving, §6.3), drag −(μ n/k)(u_w − u_s) towards the grain velocity
//            u_s of (6.5).
// The water's fields are a namespace of the driver's FieldSet (water_gamma, pore_pressure,
// water_face_velocity_*, water_<name> for the others), so checkpoints, rollback and outputs see
// both flows without copies.
//
// The coupled step (Fig 6.3, staggered), Δt the smaller of the two solvers' stable steps:
//   1. mixture  tⁿ → tⁿ⁺¹ with p_wⁿ, Sⁿ and u_wⁿ from the water (rheology, T′): the driver's
//               stages, with properties/mixture_exchange first
//   2-4. post_step/pore_water: the water's own sub-pipeline (stages water_*, in -log_view and in
//               the run log's "time in" lines under post_step/pore_water):
//      water_medium               mask, n, k of tⁿ⁺¹ from γ_mⁿ⁺¹ and |u_mⁿ⁺¹|; u_s from u_mⁿ⁺¹
//                                 and u_wⁿ
//      water_properties           the water's properties with the medium of tⁿ; Δn over the step
//      water_momentum, water_projection   momentum and drag, projection with
//                                 ∇·(n_f u_w) = −Δn/Δt (the pore fluid fills the pores the
//                                 grains open and leaves those they close)
//      water_interface_advection  the water VOF with uⁿ⁺¹
//      water_post_step            its correction to the new pore volume
//                                 (two_phase/two_phase_solver.hpp), so that Σ n γ_w V changes
//                                 only by what crosses the boundary; the medium of tⁿ⁺¹ becomes
//                                 the water's
// p_wⁿ⁺¹ and u_wⁿ⁺¹ reach the mixture in the next step's mixture_exchange.
//
// With mixture.dilatancy (physics/dilatancy.hpp, issue 23) the packing φ is a state field,
// `solid_fraction`, in two more actions of the mixture's step:
//   properties/dilatancy_law            after phase_properties (‖Dⁿ‖, pⁿ, χ p_wⁿ): φ_eq and
//                                       tan ψ per cell, the friction of η μ → max(μ + tan ψ, 0),
//                                       φ advanced over Δt by the exact logistic solution at
//                                       those frozen values
//   interface_advection/grain_packing   after vof_plic: φ carried by the mixture's own VOF fluxes,
//                                       sweep by sweep (the grain content γ φ moves with them and
//                                       is conserved as γ is)
// and the water's medium takes n = 1 − φ and the Carman-Kozeny k(φ) unless `permeability: fixed`.
// Without the section none of this exists: no field, no action, the step of chapter 6.
//
// Known limits of the model (dissertation §6.4, §7.2): the mixture density is constant (the
// saturated ρ of 6.4 even where the pores have drained); the mixture does not dilate (its volume
// is conserved) while the pore space of the water does (porosity at rest → moving). With
// dilatancy, φ changes but neither the mixture's volume nor the pore volume follows it yet
// (issue 23, later parts); tan ψ enters the cell viscosity η, not the wall and gate models that
// evaluate the rheology themselves (Coulomb slip, granular wall stress, the gate's wall).

#include <array>
#include <memory>
#include <vector>

#include "granflow/physics/mixture_coupling.hpp"
#include "granflow/solvers/solver.hpp"
#include "granflow/solvers/two_phase/two_phase_solver.hpp"

namespace granflow {

class CoupledMixtureSolver : public Solver {
 public:
  CoupledMixtureSolver(const CaseConfig& config, FieldSet& fields);
  ~CoupledMixtureSolver() override;

  std::string type() const override { return "coupled_mixture"; }
  void attach(StagePipeline& pipeline) override;
  void prepare(double time) override;
  double stableDt(double cfl) const override;
  std::vector<std::string> stateFields() const override;
  std::vector<std::string> outputFields() const override { return outputFieldsFor(config_); }
  static std::vector<std::string> outputFieldsFor(const CaseConfig& config);
  std::optional<double> monitor(const std::string& name) const override;
  // The mixture's counters, and the water's with the prefix water_.
  std::map<std::string, long long> runCounters() const override;
  void prepareOutput() override;
  bool setInitialState(double time) override;
  bool writeProfile(double time, const std::filesystem::path& run_folder) override;

  // The parts of the coupled step (public so that tests can drive them).
  void exchangeToMixture();  // χ p_w and ∇·T′ from the water's state
  const StagePipeline& waterPipeline() const { return water_pipeline_; }  // steps 2-4 above
  const FieldSet& waterFields() const { return water_fields_; }
  TwoPhaseSolver& mixture() { return *mixture_; }
  TwoPhaseSolver& water() { return *water_; }
  // Water volume Σ n_c γ_w V (m³, m² in 2-D) and its boundary inflow and clipping since the start.
  double waterVolume() const;
  // max |u| at the centres of the cells with γ > ½ (the mixture's speed, as Fig 6.9), m/s.
  double mixtureMaxSpeed() const;

 private:
  using FaceFields = std::array<std::unique_ptr<Field>, 3>;
  // mask, porosity and permeability of the medium from the mixture's current γ and speed,
  // into `mask`, `porosity`, `permeability` (cell fields of the water's set or scratch).
  void computeMedium(Field& mask, Field& porosity, Field& permeability) const;
  void computeGrainVelocity();   // u_s at the faces, into medium_velocity_
  void computeDiffusionForce();  // ∇·T′ at the faces, into diffusion_force_
  void refreshMediumGhosts();    // ghosts of the water's medium fields after they changed
  void attachWater();            // the water's sub-pipeline
  void computeNewMedium();       // the medium of tⁿ⁺¹ into new_*
  void finishWaterStep();        // the water's γ to the new pores; the new medium becomes its
  // The dilatancy law's part of the step (φ and tan ψ per cell; see above).
  void advanceSolidFraction(double dt);
  // φ carried by the mixture's VOF fluxes of the step just taken (grain_flux_), from the γⁿ and
  // γⁿ φⁿ that startCarrying() kept.
  void startCarrying();
  void carrySolidFraction(const StepContext& context);
  // Grain volume Σ γ φ V with dilatancy, φs Σ γ V without (m³, m² in 2-D).
  double grainVolume() const;
  // p_w − p_hydrostatic (output field excess_pore_pressure), Pa.
  void writeExcessPorePressure(Field& out) const;
  // Mixture volume (m³) on the upstream (x < gate or x < 0) and downstream side.
  std::array<double, 2> sideVolumes() const;

  const CaseConfig& config_;
  CaseConfig water_config_;
  FieldSet& fields_;
  FieldSet water_fields_;
  const Grid& grid_;
  MixtureComposition composition_;
  MixturePores pores_;
  std::unique_ptr<TwoPhaseSolver> mixture_, water_;
  StagePipeline water_pipeline_;
  std::unique_ptr<Field> grain_pore_pressure_;  // χ p_w, Pa
  std::unique_ptr<Field> new_mask_, new_porosity_, new_permeability_, new_cell_porosity_;
  std::unique_ptr<Field> porosity_change_;
  std::array<std::unique_ptr<Field>, 6> stress_;  // T′ components xx, yy, zz, xy, xz, yz (cells)
  std::array<std::unique_ptr<Field>, 3> slip_;    // u_m − u_w at cell centres
  FaceFields medium_velocity_, diffusion_force_;
  std::array<Field*, 3> grain_flux_{nullptr, nullptr, nullptr};  // the mixture's F (dilatancy)
  FaceFields grain_flux_fields_;
  std::unique_ptr<Field> packing_volume_, packing_content_;  // γ and γ φ through the sweeps
  double law_grain_change_ = 0.0;  // Σ over the steps of the law's Σ γ Δφ V (m³, m² in 2-D)
  double gate_x_ = 0.0;  // the section between upstream and downstream (the gate, else x = 0)
  int gate_face_ = 0;
};

}  // namespace granflow
