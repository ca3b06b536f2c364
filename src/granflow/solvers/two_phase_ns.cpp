#include "granflow/solvers/two_phase_ns.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/numerics/momentum_advection.hpp"
#include "granflow/numerics/projection.hpp"
#include "granflow/numerics/strain_rate.hpp"
#include "granflow/numerics/viscous_stress.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/solvers/porous_medium.hpp"

namespace granflow {

TwoPhaseSolver::TwoPhaseSolver(const CaseConfig& config, FieldSet& fields)
    : config_(config),
      fields_(fields),
      grid_(fields.grid()),
      phases_(phasePairOf(config)),
      transport_(grid_, VofFluxScheme::Plic) {
  const int dim = grid_.dimension();
  for (int s = 0; s < 6; ++s)
    boundaries_.sides[static_cast<std::size_t>(s)] =
        config.boundaries[static_cast<std::size_t>(s)].kind;
  for (int a = 0; a < dim; ++a)
    gravity_[static_cast<std::size_t>(a)] = config.physics.gravity[static_cast<std::size_t>(a)];

  fields_.add("gamma", Location::cell());
  fields_.add("density", Location::cell());
  fields_.add("viscosity", Location::cell());
  fields_.add("pressure", Location::cell());
  if (phases_.heavy_rheology) fields_.add("strain_rate", Location::cell());
  for (int a = 0; a < dim; ++a) {
    const Location face = Location::faceNormalTo(a);
    fields_.add(velocityFieldName(a, dim), face);
    const auto slot = static_cast<std::size_t>(a);
    face_density_[slot] = std::make_unique<Field>(grid_, face, "face_density");
    beta_[slot] = std::make_unique<Field>(grid_, face, "beta");
    advection_[slot] = std::make_unique<Field>(grid_, face, "advection");
    old_face_density_[slot] = std::make_unique<Field>(grid_, face, "old_face_density");
    mass_divergence_[slot] = std::make_unique<Field>(grid_, face, "mass_divergence");
    blocked_[slot] = std::make_unique<Field>(grid_, face, "blocked");
  }
  divergence_ = std::make_unique<Field>(grid_, Location::cell(), "divergence");
  pressure_solver_ = std::make_unique<PressurePoisson>(grid_, boundaries_.sides, "ns_");
  viscous_solver_ = std::make_unique<ViscousDiffusion>(grid_, boundaries_.sides, "viscous_");
  if (!config.porous.regions.empty())
    porous_ = std::make_unique<PorousMedium>(config, fields_, phases_);
}

TwoPhaseSolver::~TwoPhaseSolver() = default;

std::vector<std::string> TwoPhaseSolver::stateFields() const {
  // The pressure is state too: it is the next solve's initial guess, so a restart needs it to
  // take exactly the same iterations.
  std::vector<std::string> names{"gamma", "pressure"};
  for (int a = 0; a < grid_.dimension(); ++a)
    names.push_back(velocityFieldName(a, grid_.dimension()));
  return names;
}

void TwoPhaseSolver::attach(StagePipeline& pipeline) {
  pipeline.add("properties", "phase_properties",
               [this](const StepContext&) { updateProperties(); });
  pipeline.add("interface_advection", "vof_plic",
               [this](const StepContext& c) { advectInterface(c); });
  pipeline.add("momentum", "advection_gravity_viscous",
               [this](const StepContext& c) { advanceMomentum(c); });
  pipeline.add("projection", "pressure_poisson", [this](const StepContext& c) { project(c); });
  if (porous_) porous_->attach(pipeline);
}

void TwoPhaseSolver::prepare(double) {
  for (int a = 0; a < grid_.dimension(); ++a)
    enforceWallNormalVelocity(velocity(a), a, boundaries_);
  refreshVelocityGhosts();
  updateProperties();
}

void TwoPhaseSolver::refreshVelocityGhosts() {
  for (int a = 0; a < grid_.dimension(); ++a) {
    Field& u = velocity(a);
    u.updateGhosts();
    fillVelocityGhosts(u, a, boundaries_);
  }
}

double TwoPhaseSolver::stableDt(double cfl) const {
  const int dim = grid_.dimension();
  const double rate = courantRate(fields_);
  double h_min = grid_.spacing(0), g2 = 0.0;
  for (int a = 0; a < dim; ++a) {
    h_min = std::min(h_min, grid_.spacing(a));
    g2 += gravity_[static_cast<std::size_t>(a)] * gravity_[static_cast<std::size_t>(a)];
  }
  double dt = rate > 0.0 ? cfl / rate : config_.time.max_dt;
  if (g2 > 0.0) dt = std::min(dt, cfl * std::sqrt(h_min / std::sqrt(g2)));
  return dt;
}

void TwoPhaseSolver::updateProperties() {
  updateCellProperties();
  computeFaceDensities(old_face_density_);
  for (int a = 0; a < grid_.dimension(); ++a) {
    Field& rho = *old_face_density_[static_cast<std::size_t>(a)];
    rho.updateGhosts();
    extrapolateBoundaryGhosts(rho);
  }
  if (porous_) porous_->prepareStep(fields_.get("viscosity"));
}

void TwoPhaseSolver::updateCellProperties() {
  if (!phases_.heavy_rheology) {
    updatePhaseProperties(fields_.get("gamma"), phases_, fields_.get("density"),
                          fields_.get("viscosity"));
    return;
  }
  // A granular heavy phase: η from ‖D‖ of uⁿ (ghosts fresh after the last projection) and pⁿ.
  Field& strain_rate = fields_.get("strain_rate");
  {
    const GhostedVelocity u(fields_);
    auto out = strain_rate.writeOwned();
    strainRateNorm(grid_.dimension(), {grid_.spacing(0), grid_.spacing(1), grid_.spacing(2)},
                   grid_.ownedCells(), u.views(), out.view());
  }
  last_property_stats_ =
      updatePhaseProperties(fields_.get("gamma"), phases_, fields_.get("density"),
                            fields_.get("viscosity"), &strain_rate, &fields_.get("pressure"));
}

void TwoPhaseSolver::advectInterface(const StepContext& context) {
  transport_.advect(fields_, context.dt, context.step);
}

void TwoPhaseSolver::computeFaceDensities(FaceFields& target) {
  const int dim = grid_.dimension();
  Field& gamma = fields_.get("gamma");
  gamma.updateGhosts();
  extrapolateBoundaryGhosts(gamma);
  auto g = gamma.readGhosted();
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    Field& rho_f = *target[slot];
    auto rho = rho_f.writeOwned();
    const int last = grid_.cells(a);
    forEach(rho_f.owned(), [&](int i, int j, int k) {
      std::array<int, 3> left{i, j, k}, right{i, j, k};
      left[slot] -= 1;
      // A boundary face sees only its inside cell (the ghost mirrors it anyway).
      if (!grid_.periodic(a)) {
        if (right[slot] == last) right = left;
        if (left[slot] < 0) left = right;
      }
      const double gamma_face =
          0.5 * (g(left[0], left[1], left[2]) + g(right[0], right[1], right[2]));
      rho(i, j, k) = mixtureDensity(gamma_face, phases_.rho_heavy, phases_.rho_light);
    });
  }
}

void TwoPhaseSolver::advanceMomentum(const StepContext& context) {
  const int dim = grid_.dimension();
  const std::array<double, 3> spacing{grid_.spacing(0), grid_.spacing(1), grid_.spacing(2)};
  // Advection terms of all components from uⁿ (and ρ_fⁿ) before any component changes.
  const bool consistent = config_.solver.momentum_advection == "consistent";
  {
    const GhostedVelocity u(fields_);
    const auto& views = u.views();
    for (int a = 0; a < dim; ++a) {
      const auto slot = static_cast<std::size_t>(a);
      auto momentum = advection_[slot]->writeOwned();
      if (consistent) {
        auto rho = old_face_density_[slot]->readGhosted();
        auto mass = mass_divergence_[slot]->writeOwned();
        massConsistentMomentumAdvection(dim, a, spacing, advection_[slot]->owned(), views,
                                        rho.view(), mass.view(), momentum.view());
      } else {
        momentumAdvection(dim, a, spacing, advection_[slot]->owned(), views, momentum.view());
      }
    }
  }
  const double rho_low = std::min(phases_.rho_heavy, phases_.rho_light);
  const double rho_high = std::max(phases_.rho_heavy, phases_.rho_light);
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    auto u = velocity(a).writeOwned();
    auto momentum = advection_[slot]->readOwned();
    auto mass = mass_divergence_[slot]->readOwned();
    auto rho = old_face_density_[slot]->readOwned();
    auto blocked = blocked_[slot]->readOwned();
    forEach(velocity(a).owned(), [&](int i, int j, int k) {
      if (blocked(i, j, k) > 0.5) return;  // a gate holds
      if (!consistent) {
        u(i, j, k) -= context.dt * momentum(i, j, k);
        return;
      }
      const double rho_new =
          std::clamp(rho(i, j, k) - context.dt * mass(i, j, k), rho_low, rho_high);
      u(i, j, k) = (rho(i, j, k) * u(i, j, k) - context.dt * momentum(i, j, k)) / rho_new;
    });
  }
  for (int a = 0; a < dim; ++a) enforceWallNormalVelocity(velocity(a), a, boundaries_);
  computeFaceDensities(face_density_);
  if (phases_.heavy_rheology || phases_.eta_heavy > 0.0 || phases_.eta_light > 0.0)
    applyViscosity(context.dt);
  // Gravity last, right before the projection that balances it: a fluid at rest then stays
  // exactly at rest (added before the viscous step, g Δt would shear against the side walls).
  for (int a = 0; a < dim; ++a) {
    const double g = gravity_[static_cast<std::size_t>(a)];
    if (g == 0.0) continue;
    auto u = velocity(a).writeOwned();
    auto blocked = blocked_[static_cast<std::size_t>(a)]->readOwned();
    forEach(velocity(a).owned(), [&](int i, int j, int k) {
      if (blocked(i, j, k) <= 0.5) u(i, j, k) += context.dt * g;
    });
    enforceWallNormalVelocity(velocity(a), a, boundaries_);
  }
}

void TwoPhaseSolver::applyViscosity(double dt) {
  const int dim = grid_.dimension();
  const std::array<double, 3> spacing{grid_.spacing(0), grid_.spacing(1), grid_.spacing(2)};
  Field& eta = fields_.get("viscosity");
  eta.updateGhosts();
  extrapolateBoundaryGhosts(eta);
  double diffusion = 0.0;
  {
    auto eta_view = eta.readGhosted();
    for (int a = 0; a < dim; ++a) {
      auto rho = face_density_[static_cast<std::size_t>(a)]->readOwned();
      diffusion = std::max(diffusion, viscousDiffusionNumber(dim, a, spacing, velocity(a).owned(),
                                                             eta_view.view(), rho.view(), dt));
    }
  }
  last_diffusion_number_ = grid_.max(diffusion);
  refreshVelocityGhosts();
  if (last_diffusion_number_ <= kExplicitViscosityLimit) {
    // Far inside forward Euler's stability bound (water and air): explicit, no linear solve.
    {
      const GhostedVelocity u(fields_);
      auto eta_view = eta.readGhosted();
      for (int a = 0; a < dim; ++a) {
        Field& force = *advection_[static_cast<std::size_t>(a)];
        auto out = force.writeOwned();
        viscousForce(dim, a, spacing, force.owned(), u.views(), eta_view.view(), out.view());
      }
    }
    for (int a = 0; a < dim; ++a) {
      const auto slot = static_cast<std::size_t>(a);
      auto velocity_owned = velocity(a).writeOwned();
      auto force = advection_[slot]->readOwned();
      auto rho = face_density_[slot]->readOwned();
      auto blocked = blocked_[slot]->readOwned();
      forEach(velocity(a).owned(), [&](int i, int j, int k) {
        if (blocked(i, j, k) > 0.5) return;
        velocity_owned(i, j, k) += dt * force(i, j, k) / rho(i, j, k);
      });
    }
    for (int a = 0; a < dim; ++a) enforceWallNormalVelocity(velocity(a), a, boundaries_);
    last_viscous_iterations_ = 0;
    return;
  }
  std::array<Field*, 3> u{nullptr, nullptr, nullptr};
  std::array<const Field*, 3> rho{nullptr, nullptr, nullptr}, blocked{nullptr, nullptr, nullptr};
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    u[slot] = &velocity(a);
    rho[slot] = face_density_[slot].get();
    blocked[slot] = blocked_[slot].get();
  }
  last_viscous_iterations_ = viscous_solver_->solve(dt, eta, rho, u, blocked, true);
}

void TwoPhaseSolver::project(const StepContext& context) {
  const int dim = grid_.dimension();
  std::array<const Field*, 3> beta{nullptr, nullptr, nullptr};
  std::array<Field*, 3> u{nullptr, nullptr, nullptr};
  std::array<const Field*, 3> u_read{nullptr, nullptr, nullptr};
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    {
      auto b = beta_[slot]->writeOwned();
      auto rho = face_density_[slot]->readOwned();
      auto blocked = blocked_[slot]->readOwned();
      forEach(beta_[slot]->owned(), [&](int i, int j, int k) {
        b(i, j, k) = blocked(i, j, k) > 0.5 ? 0.0 : context.dt / rho(i, j, k);
      });
    }
    beta[slot] = beta_[slot].get();
    u[slot] = &velocity(a);
    u_read[slot] = &velocity(a);
  }
  if (porous_) applyPorousDrag(context.dt);
  refreshVelocityGhosts();
  faceDivergence(grid_, u_read, *divergence_);
  pressure_solver_->assemble(beta);
  Field& pressure = fields_.get("pressure");
  last_pressure_iterations_ = pressure_solver_->solve(*divergence_, pressure);
  projectVelocity(beta, pressure, u, boundaries_.sides, 0.0);
  refreshVelocityGhosts();
}

std::vector<std::string> TwoPhaseSolver::outputFields() const {
  std::vector<std::string> names{"gamma", "velocity", "pressure", "density", "viscosity"};
  if (porous_) names.insert(names.end(), {"porosity", "permeability", "porous_mask"});
  return names;
}

// The implicit sink on u** and the projection's β (solvers/porous_medium.hpp).
void TwoPhaseSolver::applyPorousDrag(double dt) {
  std::array<const Field*, 3> rho{nullptr, nullptr, nullptr};
  std::array<Field*, 3> u{nullptr, nullptr, nullptr}, beta{nullptr, nullptr, nullptr};
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    rho[slot] = face_density_[slot].get();
    u[slot] = &velocity(a);
    beta[slot] = beta_[slot].get();
  }
  porous_->applyImplicitDrag(dt, rho, u, beta);
}

std::optional<double> TwoPhaseSolver::monitor(const std::string& name) const {
  if (name == "linear_iterations")
    return static_cast<double>(last_pressure_iterations_ + last_viscous_iterations_);
  if (name == "pressure_iterations") return static_cast<double>(last_pressure_iterations_);
  if (name == "viscous_diffusion_number") return last_diffusion_number_;
  if (name == "held_volume") return porous_ ? porous_->heldVolume() : 0.0;
  if (name == "pressure_clipped_cells")
    return static_cast<double>(last_property_stats_.pressure_clipped);
  return std::nullopt;
}

}  // namespace granflow
