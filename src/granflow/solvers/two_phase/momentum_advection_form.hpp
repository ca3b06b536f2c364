#pragma once
// The momentum advection of the two-phase step, u* = uⁿ − Δt ∇·(u u) in one of its forms
// (solver.momentum_advection; numerics/momentum_advection.hpp), chosen once:
//   velocity    u advected alone, explicit van Leer TVD fluxes
//   consistent  the face density carried with the momentum fluxes (ρ u)* = ρⁿ uⁿ − Δt ∇·(ρ u u),
//               u* = (ρ u)*/ρ_new (large density ratios)
//   vof_flux    the same with the interface_advection's own face mass fluxes (mass and momentum
//               move together to round-off), u* kept within the range of uⁿ around the face
//   porous      (consistent or vof_flux with a porous medium) the convective form ρ u·∇u of
//               Wang et al.'s intrinsic momentum equation: the mass-consistent fluxes less their
//               dilatation part, so water entering or leaving the pores is neither compressed
//               nor stretched
// All terms are taken from uⁿ (and ρ_fⁿ) before any component changes.

#include <array>
#include <map>
#include <memory>
#include <string>

#include "granflow/solvers/two_phase/two_phase_state.hpp"

namespace granflow {

class MomentumAdvectionForm {
 public:
  virtual ~MomentumAdvectionForm() = default;
  // u ← u* on the owned faces of every axis (wall-normal components not yet enforced).
  virtual void advance(const StepContext& context) = 0;
  // The face fields the VOF sweeps write their heavy-volume fluxes to (vof_flux), else null;
  // acceptVofFluxes() turns them into mass fluxes once the sweeps of step `step` are done.
  virtual const std::array<Field*, 3>* vofMassFluxes() { return nullptr; }
  virtual void acceptVofFluxes(double /*dt*/, long long /*step*/) {}
  // Largest |ρ_new − ρ_f(γⁿ⁺¹)| / ρ_max of the last step, for the forms that carry mass (0 for
  // the others, and before the first step). Collective.
  virtual double faceDensityMismatch() const { return 0.0; }
  virtual std::map<std::string, long long> runCounters() const { return {}; }
};

std::unique_ptr<MomentumAdvectionForm> makeMomentumAdvectionForm(TwoPhaseState& state);

}  // namespace granflow
