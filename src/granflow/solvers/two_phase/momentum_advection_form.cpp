#include "granflow/solvers/two_phase/momentum_advection_form.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/numerics/momentum_advection.hpp"

namespace granflow {

namespace {

std::array<double, 3> spacingOf(const Grid& grid) {
  return {grid.spacing(0), grid.spacing(1), grid.spacing(2)};
}

FaceFields makeFaceFields(const Grid& grid, const char* name) {
  FaceFields set;
  for (int a = 0; a < grid.dimension(); ++a)
    set[static_cast<std::size_t>(a)] =
        std::make_unique<Field>(grid, Location::faceNormalTo(a), name);
  return set;
}

// The mass-consistent terms of every axis from uⁿ and ρ_fⁿ: ∇·(ρ u u) into the state's scratch,
// ∇·(ρ u) into `mass` and, with `dilatation`, the transport velocity's divergence D there.
void massConsistentTerms(TwoPhaseState& state, FaceFields& mass, FaceFields* dilatation) {
  const Grid& grid = state.grid;
  const int dim = grid.dimension();
  const GhostedVelocity u(state.fields);
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    Field& terms = *state.scratch[slot];
    auto momentum = terms.writeOwned();
    auto rho = state.old_face_density[slot]->readGhosted();
    auto mass_out = mass[slot]->writeOwned();
    std::optional<Field::Access<double>> d;
    if (dilatation) d.emplace((*dilatation)[slot]->writeOwned());
    massConsistentMomentumAdvection(dim, a, spacingOf(grid), terms.owned(), u.views(), rho.view(),
                                    mass_out.view(), momentum.view(), d ? d->view() : FieldView());
  }
}

// For every axis, the owned faces' u (to update), ∇·(ρ u u), ∇·(ρ u) and ρ_fⁿ, handed to
// update(axis, u, momentum, mass, rho).
template <class Update>
void updateEachAxis(TwoPhaseState& state, FaceFields& mass_divergence, Update&& update) {
  for (int a = 0; a < state.grid.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    auto u = state.velocity(a).writeOwned();
    auto momentum = state.scratch[slot]->readOwned();
    auto mass = mass_divergence[slot]->readOwned();
    auto rho = state.old_face_density[slot]->readOwned();
    update(a, u, momentum, mass, rho);
  }
}

class VelocityForm final : public MomentumAdvectionForm {
 public:
  explicit VelocityForm(TwoPhaseState& state) : state_(state) {}
  void advance(const StepContext& context) override {
    const Grid& grid = state_.grid;
    const int dim = grid.dimension();
    {
      const GhostedVelocity u(state_.fields);
      for (int a = 0; a < dim; ++a) {
        Field& terms = *state_.scratch[static_cast<std::size_t>(a)];
        auto momentum = terms.writeOwned();
        momentumAdvection(dim, a, spacingOf(grid), terms.owned(), u.views(), momentum.view());
      }
    }
    for (int a = 0; a < dim; ++a) {
      auto u = state_.velocity(a).writeOwned();
      auto momentum = state_.scratch[static_cast<std::size_t>(a)]->readOwned();
      forEach(state_.velocity(a).owned(),
              [&](int i, int j, int k) { u(i, j, k) -= context.dt * momentum(i, j, k); });
    }
  }

 private:
  TwoPhaseState& state_;
};

// The forms that carry the face density: ρ_new = ρⁿ − Δt ∇·(ρ u), clamped to the phases' range,
// kept for the monitor face_density_mismatch.
class MassCarryingForm : public MomentumAdvectionForm {
 public:
  explicit MassCarryingForm(TwoPhaseState& state)
      : state_(state),
        mass_divergence_(makeFaceFields(state.grid, "mass_divergence")),
        transported_density_(makeFaceFields(state.grid, "transported_density")),
        rho_low_(std::min(state.phases.rho_heavy, state.phases.rho_light)),
        rho_high_(std::max(state.phases.rho_heavy, state.phases.rho_light)) {}

  double faceDensityMismatch() const override {
    if (!stored_) return 0.0;
    const Grid& grid = state_.grid;
    double worst = 0.0;
    for (int a = 0; a < grid.dimension(); ++a) {
      const auto slot = static_cast<std::size_t>(a);
      auto rho_new = transported_density_[slot]->readOwned();
      auto rho = state_.face_density[slot]->readOwned();
      const int faces = grid.cells(a);
      const bool periodic = grid.periodic(a);
      forEach(state_.face_density[slot]->owned(), [&](int i, int j, int k) {
        const int index = a == 0 ? i : (a == 1 ? j : k);
        if (!periodic && (index == 0 || index == faces)) return;  // ρ_f is the inside cell's
        worst = std::max(worst, std::abs(rho_new(i, j, k) - rho(i, j, k)));
      });
    }
    return grid.max(worst) / std::max(state_.phases.rho_heavy, state_.phases.rho_light);
  }

 protected:
  double transported(double rho, double dt, double mass) const {
    return std::clamp(rho - dt * mass, rho_low_, rho_high_);
  }
  TwoPhaseState& state_;
  FaceFields mass_divergence_, transported_density_;
  double rho_low_, rho_high_;
  bool stored_ = false;  // transported_density_ holds a step's ρ_new
};

class MassConsistentForm final : public MassCarryingForm {
 public:
  using MassCarryingForm::MassCarryingForm;
  void advance(const StepContext& context) override {
    massConsistentTerms(state_, mass_divergence_, nullptr);
    updateEachAxis(state_, mass_divergence_,
                   [&](int a, auto& u, const auto& momentum, const auto& mass, const auto& rho) {
                     auto kept = transported_density_[static_cast<std::size_t>(a)]->writeOwned();
                     forEach(state_.velocity(a).owned(), [&](int i, int j, int k) {
                       const double rho_new = transported(rho(i, j, k), context.dt, mass(i, j, k));
                       u(i, j, k) =
                           (rho(i, j, k) * u(i, j, k) - context.dt * momentum(i, j, k)) / rho_new;
                       kept(i, j, k) = rho_new;
                     });
                   });
    stored_ = true;
  }
};

class FluxConsistentForm final : public MassCarryingForm {
 public:
  explicit FluxConsistentForm(TwoPhaseState& state)
      : MassCarryingForm(state),
        face_mass_flux_(makeFaceFields(state.grid, "face_mass_flux")),
        upwind_advection_(makeFaceFields(state.grid, "upwind_advection")),
        flux_targets_(state.writableFaceFields(face_mass_flux_)) {}

  const std::array<Field*, 3>* vofMassFluxes() override { return &flux_targets_; }

  // m_b = ρ_light u_b + (ρ_heavy − ρ_light) F_b h_b / Δt from the F the sweeps left, ghosts
  // filled.
  void acceptVofFluxes(double dt, long long step) override {
    const Grid& grid = state_.grid;
    const double contrast = state_.phases.rho_heavy - state_.phases.rho_light;
    for (int a = 0; a < grid.dimension(); ++a) {
      Field& flux = *face_mass_flux_[static_cast<std::size_t>(a)];
      {
        auto m = flux.writeOwned();
        auto u = state_.velocity(a).readOwned();
        const double per_volume = contrast * grid.spacing(a) / dt;
        forEach(flux.owned(), [&](int i, int j, int k) {
          m(i, j, k) = state_.phases.rho_light * u(i, j, k) + per_volume * m(i, j, k);
        });
      }
      flux.updateGhosts();
      extrapolateBoundaryGhosts(flux);
    }
    flux_step_ = step;
  }

  void advance(const StepContext& context) override {
    const Grid& grid = state_.grid;
    const int dim = grid.dimension();
    if (flux_step_ != context.step)
      throw std::logic_error(
          "two_phase: the flux-consistent momentum advection needs this step's VOF fluxes "
          "(run interface_advection before momentum)");
    {
      const GhostedVelocity u(state_.fields);
      for (int a = 0; a < dim; ++a) {
        const auto slot = static_cast<std::size_t>(a);
        Field& terms = *state_.scratch[slot];
        auto momentum = terms.writeOwned();
        auto mass = mass_divergence_[slot]->writeOwned();
        std::vector<Field::Access<const double>> fluxes;
        fluxes.reserve(static_cast<std::size_t>(dim));
        std::array<ConstFieldView, 3> flux_views{};
        for (int b = 0; b < dim; ++b) {
          fluxes.push_back(face_mass_flux_[static_cast<std::size_t>(b)]->readGhosted());
          flux_views[static_cast<std::size_t>(b)] = fluxes.back().view();
        }
        auto upwind = upwind_advection_[slot]->writeOwned();
        fluxConsistentMomentumAdvection(dim, a, spacingOf(grid), terms.owned(), u.views(),
                                        flux_views, mass.view(), momentum.view(), upwind.view());
      }
    }
    updateEachAxis(
        state_, mass_divergence_,
        [&](int a, auto& u, const auto& momentum, const auto& mass, const auto& rho) {
          const auto slot = static_cast<std::size_t>(a);
          // u* within the range of uⁿ around the face (numerics/momentum_advection.hpp).
          const GhostedVelocity old_velocity(state_.fields);  // uⁿ: the update writes owned values
          const ConstFieldView un = old_velocity[a];
          auto upwind = upwind_advection_[slot]->readOwned();
          auto kept = transported_density_[slot]->writeOwned();
          long long fallbacks = 0;
          forEach(state_.velocity(a).owned(), [&](int i, int j, int k) {
            const double rho_new = transported(rho(i, j, k), context.dt, mass(i, j, k));
            double lower = un(i, j, k), upper = lower;
            for (int b = 0; b < dim; ++b)
              for (const int side : {-1, 1}) {
                const double value =
                    un(i + side * (b == 0), j + side * (b == 1), k + side * (b == 2));
                lower = std::min(lower, value);
                upper = std::max(upper, value);
              }
            const AdvectedVelocity advected =
                advectedVelocityWithinBounds(rho(i, j, k), rho_new, u(i, j, k), context.dt,
                                             momentum(i, j, k), upwind(i, j, k), lower, upper);
            u(i, j, k) = advected.value;
            fallbacks += advected.fell_back ? 1 : 0;
            kept(i, j, k) = rho_new;
          });
          fallbacks_ += grid.sum(fallbacks);
        });
    stored_ = true;
  }

  // Face updates that left the range of uⁿ around them with van Leer and took first-order upwind.
  std::map<std::string, long long> runCounters() const override {
    return {{"momentum_upwind_fallbacks", fallbacks_}};
  }

 private:
  FaceFields face_mass_flux_, upwind_advection_;
  std::array<Field*, 3> flux_targets_;
  long long flux_step_ = -1;  // the step whose VOF fluxes face_mass_flux_ holds
  long long fallbacks_ = 0;
};

// ∇·u ≠ 0 at the edges of the medium (∇·(n u) = 0): the mass-consistent fluxes less their
// dilatation part ρ_f D (resp. ρ_f u D); D = 0 to round-off away from the medium's edges.
class PorousConvectiveForm final : public MomentumAdvectionForm {
 public:
  explicit PorousConvectiveForm(TwoPhaseState& state)
      : state_(state),
        mass_divergence_(makeFaceFields(state.grid, "mass_divergence")),
        transport_divergence_(makeFaceFields(state.grid, "transport_divergence")),
        rho_low_(std::min(state.phases.rho_heavy, state.phases.rho_light)),
        rho_high_(std::max(state.phases.rho_heavy, state.phases.rho_light)) {}

  void advance(const StepContext& context) override {
    massConsistentTerms(state_, mass_divergence_, &transport_divergence_);
    updateEachAxis(
        state_, mass_divergence_,
        [&](int a, auto& u, const auto& momentum, const auto& mass, const auto& rho) {
          auto dilatation = transport_divergence_[static_cast<std::size_t>(a)]->readOwned();
          forEach(state_.velocity(a).owned(), [&](int i, int j, int k) {
            const double r = rho(i, j, k), d = dilatation(i, j, k);
            const double rho_new =
                std::clamp(r - context.dt * (mass(i, j, k) - r * d), rho_low_, rho_high_);
            u(i, j, k) =
                (r * u(i, j, k) - context.dt * (momentum(i, j, k) - r * u(i, j, k) * d)) / rho_new;
          });
        });
  }

 private:
  TwoPhaseState& state_;
  FaceFields mass_divergence_, transport_divergence_;
  double rho_low_, rho_high_;
};

}  // namespace

std::unique_ptr<MomentumAdvectionForm> makeMomentumAdvectionForm(TwoPhaseState& state) {
  const MomentumAdvection form = state.config.solver.momentum_advection;
  if (form == MomentumAdvection::Velocity) return std::make_unique<VelocityForm>(state);
  if (state.porous) return std::make_unique<PorousConvectiveForm>(state);
  if (form == MomentumAdvection::VofFlux) return std::make_unique<FluxConsistentForm>(state);
  return std::make_unique<MassConsistentForm>(state);
}

}  // namespace granflow
