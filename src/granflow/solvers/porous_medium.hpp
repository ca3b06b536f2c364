#pragma once
// A porous medium inside the two-phase solver: the Darcy-Forchheimer sink of
// physics/darcy_forchheimer.hpp (dissertation eqs 5.3-5.6, Wang et al. 2015), switched on by a
// mask field (the dissertation's change to porousInterFoam, §5.1), taken implicitly.
//
// Formulation (§5.1, eq 5.4): the solver's u is the INTRINSIC (pore) velocity of Wang et al.
// everywhere, with ∇·u = 0 and the VOF equation ∂γ/∂t + ∇·(γ u) = 0 unchanged, and
//   ρ (∂u/∂t + ∇·(u u)) = −∇p + ∇·(η (∇u + ∇uᵀ)) + ρ g + m S,   S = −(η d + ½ ρ |u| f) u,
// Vp = 0 (a static medium; the coupled solver will move it), m ∈ [0, 1] the mask. Inside a
// uniform medium this is exactly Darcy-Forchheimer for the Darcy flux q = n u (and the phreatic
// surface falls at q/n = u, so the storage is right as well). As in the dissertation's solver,
// the porosity does not enter the continuity and VOF equations: across the boundary between
// the medium and clear water the intrinsic velocity, not q, is continuous. Water volumes and
// "discharges" of this model are therefore Σ γ V and ∫ u; the Darcy discharge of the medium is
// n ∫ u (what the tests compare with Darcy and Dupuit).
//
// Fields (cells, in the FieldSet, written to VTK on request): porous_mask m (the fraction of the
// cell inside a porous region), porosity n (1 outside), permeability k (m², 0 outside). They are
// read again at the start of every step, so any code may move or reshape the medium between
// steps by rewriting them (or call fillFromRegions). Faces take the mean of the two cells'
// m d and m f, and of the cell viscosities.
//
// A held level (the steady drainage of §5.6): after every step γ in a box is reset to the fill
// below the level; the added volume is summed (monitor held_volume) so balances can close.
//
// Implicit sink: a_f = (η_f d_f + ½ ρ_f |uⁿ|_f f_f)/ρ_f (|u| lagged, Picard; exact at a steady
// state), then u^{n+1} = (u* − Δt/ρ_f ∇p)/(1 + Δt a_f) through the projection
// (numerics/porous_drag.hpp): the Poisson face coefficient is Δt/(ρ_f (1 + Δt a_f)). Where
// m = 0 the sink is exactly zero and u, β are untouched.

#include <array>
#include <memory>

#include "granflow/case/case_config.hpp"
#include "granflow/grid/field.hpp"
#include "granflow/solvers/phase_transport.hpp"
#include "granflow/solvers/solver.hpp"

namespace granflow {

class PorousMedium {
 public:
  PorousMedium(const CaseConfig& config, FieldSet& fields, const PhasePair& phases);

  // porous_mask, porosity and permeability from the case regions (sub-cell samples; in a cell
  // several regions share, n and k are those of the region holding most samples).
  void fillFromRegions();
  // Start of a step: cell m d, m f from the fields, and the face parts η_f d_f and ½ f_f |uⁿ|_f.
  // The velocity ghosts must be fresh.
  void prepareStep(Field& viscosity);
  // In the projection, before the divergence of u*: scales u* and β on every face.
  void applyImplicitDrag(double dt, const std::array<const Field*, 3>& face_density,
                         const std::array<Field*, 3>& u, const std::array<Field*, 3>& beta);
  double lastMaxRate() const { return last_max_rate_; }  // largest a_f of the last step, 1/s
  // A held reservoir level (porous.held_level): a post_step action resets γ in its box.
  void attach(StagePipeline& pipeline);
  void holdLevel();
  double heldVolume() const { return held_volume_; }  // Σ of the volume added by holdLevel

 private:
  using FaceFields = std::array<std::unique_ptr<Field>, 3>;
  const CaseConfig& config_;
  FieldSet& fields_;
  const Grid& grid_;
  std::vector<double> region_permeability_;  // m², per case region
  std::unique_ptr<Field> cell_d_, cell_f_;
  FaceFields linear_, quadratic_, scratch_;
  double last_max_rate_ = 0.0;
  double held_volume_ = 0.0;
};

}  // namespace granflow
