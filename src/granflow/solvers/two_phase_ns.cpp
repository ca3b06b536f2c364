#include "granflow/solvers/two_phase_ns.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/numerics/momentum_advection.hpp"
#include "granflow/numerics/porous_drag.hpp"
#include "granflow/numerics/projection.hpp"
#include "granflow/numerics/strain_rate.hpp"
#include "granflow/numerics/viscous_stress.hpp"
#include "granflow/physics/bed_friction.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/physics/wall_stress.hpp"
#include "granflow/solvers/porous_medium.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {

namespace {
// Grid axis normal to side `side` (0 x_min ... 5 z_min; the vertical is the last grid axis).
int wallAxis(int side, int dimension) {
  const int physical = side / 2;
  return physical == 2 ? dimension - 1 : physical;
}

// Calls visit(i, j, k, left, right) for each owned face of `faces` (a face field normal to the
// axis `a`, tangential to the wall) in the cell row `row` along `normal`, the faces next to that
// wall, with the two cells the face lies between (the inside one twice at a non-periodic end).
template <class Visit>
void forEachWallFace(const Grid& grid, const Field& faces, int normal, int row, int a,
                     Visit&& visit) {
  const auto sn = static_cast<std::size_t>(normal), sa = static_cast<std::size_t>(a);
  const int count = grid.cells(a) + (grid.periodic(a) ? 0 : 1);
  forEach(faces.owned(), [&](int i, int j, int k) {
    const std::array<int, 3> f{i, j, k};
    if (f[sn] != row) return;
    std::array<int, 3> left = f, right = f;
    left[sa] -= 1;
    if (!grid.periodic(a)) {
      if (f[sa] == 0) left = right;
      if (f[sa] == count - 1) right = left;
    }
    visit(i, j, k, left, right);
  });
}
}  // namespace

TwoPhaseSolver::TwoPhaseSolver(const CaseConfig& config, FieldSet& fields,
                               const std::string& options_prefix)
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
  if (phases_.heavy_rheology)
    for (const char* name : {"strain_rate", "inertial_number", "yield_function"})
      fields_.add(name, Location::cell());
  for (int a = 0; a < dim; ++a) {
    const Location face = Location::faceNormalTo(a);
    fields_.add(velocityFieldName(a, dim), face);
    const auto slot = static_cast<std::size_t>(a);
    face_density_[slot] = std::make_unique<Field>(grid_, face, "face_density");
    beta_[slot] = std::make_unique<Field>(grid_, face, "beta");
    advection_[slot] = std::make_unique<Field>(grid_, face, "advection");
    old_face_density_[slot] = std::make_unique<Field>(grid_, face, "old_face_density");
    mass_divergence_[slot] = std::make_unique<Field>(grid_, face, "mass_divergence");
    face_mass_flux_[slot] = std::make_unique<Field>(grid_, face, "face_mass_flux");
    transported_density_[slot] = std::make_unique<Field>(grid_, face, "transported_density");
    upwind_advection_[slot] = std::make_unique<Field>(grid_, face, "upwind_advection");
    blocked_[slot] = std::make_unique<Field>(grid_, face, "blocked");
  }
  divergence_ = std::make_unique<Field>(grid_, Location::cell(), "divergence");
  incremental_ = config.solver.pressure_splitting == PressureSplitting::Incremental;
  projected_ = config.solver.pressure_splitting == PressureSplitting::Projected;
  pressure_increment_ = std::make_unique<Field>(grid_, Location::cell(), "pressure_increment");
  inverse_viscosity_ = std::make_unique<Field>(grid_, Location::cell(), "inverse_viscosity");
  // The atmosphere beyond open sides: the light phase at rest, p = 0 at the top of the domain.
  atmosphere_.reference[static_cast<std::size_t>(grid_.verticalAxis())] =
      grid_.faceCoordinate(grid_.verticalAxis(), grid_.cells(grid_.verticalAxis()));
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    if (a != grid_.verticalAxis()) atmosphere_.reference[slot] = grid_.origin(a);
    if (!grid_.periodic(a)) atmosphere_.weight[slot] = phases_.rho_light * gravity_[slot];
  }
  if (phases_.heavy_rheology) {
    air_pore_pressure_ = std::make_unique<Field>(grid_, Location::cell(), "air_pore_pressure");
    const auto air_at = [&](int i, int j, int k) {
      const auto centre = [&](int axis, int index) {
        return axis < dim ? grid_.cellCentre(axis, index) : 0.0;
      };
      return atmosphere_.at({centre(0, i), centre(1, j), centre(2, k)});
    };
    {
      auto owned = air_pore_pressure_->writeOwned();
      forEach(air_pore_pressure_->owned(),
              [&](int i, int j, int k) { owned(i, j, k) = air_at(i, j, k); });
    }
    // The same formula beyond the domain's sides (no extrapolation needed: it is linear).
    auto ghosted = air_pore_pressure_->writeGhosted();
    forEach(air_pore_pressure_->ghosted(),
            [&](int i, int j, int k) { ghosted(i, j, k) = air_at(i, j, k); });
    pore_pressure_ = air_pore_pressure_.get();
  }
  if (config.gate)
    gate_face_ =
        static_cast<int>(std::lround((config.gate->position - grid_.origin(0)) / grid_.spacing(0)));
  PressureSolverSettings pressure_settings;
  pressure_settings.rtol = config.solver.pressure_tolerance;
  pressure_solver_ = std::make_unique<PressurePoisson>(grid_, boundaries_.sides,
                                                       options_prefix + "ns_", pressure_settings);
  viscous_solver_ =
      std::make_unique<ViscousDiffusion>(grid_, boundaries_.sides, options_prefix + "viscous_");
  // Granular η = μ p/‖D‖: edge viscosities as mean stress over mean ‖D‖ (viscous_diffusion.hpp).
  if (phases_.heavy_rheology) viscous_solver_->setStrainRate(&fields_.get("strain_rate"));
  for (int side = 0; side < 6; ++side) {
    if (!config.boundaries[static_cast<std::size_t>(side)].friction_coefficient) continue;
    const int normal = wallAxis(side, dim);
    std::array<const Field*, 3> caps{nullptr, nullptr, nullptr};
    for (int a = 0; a < dim; ++a) {
      if (a == normal) continue;
      auto& cap = wall_viscosity_cap_[static_cast<std::size_t>(side)][static_cast<std::size_t>(a)];
      cap = std::make_unique<Field>(grid_, Location::faceNormalTo(a), "wall_viscosity_cap");
      caps[static_cast<std::size_t>(a)] = cap.get();
    }
    viscous_solver_->setWallViscosityCap(side, caps);
  }
  if (phases_.heavy_rheology && config.solver.granular_wall_stress == GranularWallStress::Wall)
    for (int normal = 0; normal < dim; ++normal)
      for (bool high : {false, true}) {
        const int side = sideOf(normal, high, dim);
        const auto s = static_cast<std::size_t>(side);
        if (boundaries_.sides[s] != BoundaryKind::NoSlipWall ||
            config.boundaries[s].friction_coefficient)
          continue;
        std::array<const Field*, 3> walls{nullptr, nullptr, nullptr};
        for (int a = 0; a < dim; ++a) {
          if (a == normal) continue;
          auto& wall = wall_viscosity_[s][static_cast<std::size_t>(a)];
          wall = std::make_unique<Field>(grid_, Location::faceNormalTo(a), "wall_viscosity");
          walls[static_cast<std::size_t>(a)] = wall.get();
        }
        viscous_solver_->setWallViscosity(side, walls);
      }
  if (!config.porous.regions.empty() || config.porous.external) {
    porous_ = std::make_unique<PorousMedium>(config, fields_, phases_);
    for (int a = 0; a < dim; ++a)
      transport_divergence_[static_cast<std::size_t>(a)] =
          std::make_unique<Field>(grid_, Location::faceNormalTo(a), "transport_divergence");
  }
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
  pipeline.add("properties", "phase_properties", [this](const StepContext& c) {
    if (config_.gate) updateGate(c.time + c.dt);
    updateProperties();
  });
  pipeline.add("interface_advection", "vof_plic",
               [this](const StepContext& c) { advectInterface(c); });
  pipeline.add("momentum", "advection_gravity_viscous",
               [this](const StepContext& c) { advanceMomentum(c); });
  pipeline.add("projection", "pressure_poisson", [this](const StepContext& c) { project(c); });
  if (porous_) porous_->attach(pipeline);
}

void TwoPhaseSolver::prepare(double time) {
  if (config_.gate) updateGate(time);
  for (int a = 0; a < grid_.dimension(); ++a)
    enforceWallNormalVelocity(velocity(a), a, boundaries_);
  refreshVelocityGhosts();
  if (phases_.heavy_rheology) initialisePressure();
  updateProperties();
}

void TwoPhaseSolver::initialisePressure() {
  // Only a fresh start: a restart (or a user's program) brings its own pressure.
  Field& pressure = fields_.get("pressure");
  double norm = 0.0;
  GF_PETSC(VecNorm(pressure.global(), NORM_INFINITY, &norm));
  if (norm != 0.0) return;
  // The pressure that balances gravity in the initial state: project uⁿ + τ g (τ = 1 s; p does
  // not depend on it) and keep p, not the velocity.
  const int dim = grid_.dimension();
  std::array<std::unique_ptr<Field>, 3> saved;
  for (int a = 0; a < dim; ++a) {
    saved[static_cast<std::size_t>(a)] =
        std::make_unique<Field>(grid_, Location::faceNormalTo(a), "saved_velocity");
    saved[static_cast<std::size_t>(a)]->copyFrom(velocity(a));
  }
  updateCellProperties();
  computeFaceDensities(face_density_);
  const StepContext unit{0.0, 1.0, 0};
  for (int a = 0; a < dim; ++a) {
    const double g = gravity_[static_cast<std::size_t>(a)];
    auto u = velocity(a).writeOwned();
    forEach(velocity(a).owned(), [&](int i, int j, int k) { u(i, j, k) += g; });
  }
  for (int a = 0; a < dim; ++a) enforceWallNormalVelocity(velocity(a), a, boundaries_);
  applyBlockedFaces();
  project(unit);
  for (int a = 0; a < dim; ++a) velocity(a).copyFrom(*saved[static_cast<std::size_t>(a)]);
  refreshVelocityGhosts();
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
  double rate = courantRate(fields_);
  if (porous_) rate = std::max(rate, porous_->porousCourantRate());
  double h_min = grid_.spacing(0), g2 = 0.0;
  for (int a = 0; a < dim; ++a) {
    h_min = std::min(h_min, grid_.spacing(a));
    g2 += gravity_[static_cast<std::size_t>(a)] * gravity_[static_cast<std::size_t>(a)];
  }
  double dt = rate > 0.0 ? cfl / rate : config_.time.max_dt;
  // The interface moves explicitly under the implicit pressure: the grid's shortest gravity wave
  // (ω² ≈ |g| (2√2 − 2) / h in 2-D) is stable while ω Δt < 2, i.e. Δt < 2.2 sqrt(h / |g|).
  const double gravity_cfl = config_.time.gravity_wave_cfl.value_or(cfl);
  if (g2 > 0.0) dt = std::min(dt, gravity_cfl * std::sqrt(h_min / std::sqrt(g2)));
  // A moving gate: its lip crosses at most CFL cells per step while it is in the domain.
  if (config_.gate && config_.gate->motion.kind != GateMotion::Instantaneous &&
      gate_lip_ < grid_.cells(dim - 1) * grid_.spacing(dim - 1) && config_.gate->motion.v0 > 0.0)
    dt = std::min(dt, cfl * grid_.spacing(dim - 1) / config_.gate->motion.v0);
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
  // At a Coulomb-slip wall the slip is a jump at the wall, not a shear of the material next to
  // it: the strain rate sees those walls as free-slip (zero wall shear). Restored below.
  if (hasWallFriction()) {
    VelocityBoundaries material = boundaries_;
    for (int side = 0; side < 6; ++side)
      if (config_.boundaries[static_cast<std::size_t>(side)].friction_coefficient)
        material.sides[static_cast<std::size_t>(side)] = BoundaryKind::FreeSlipWall;
    for (int a = 0; a < grid_.dimension(); ++a) fillVelocityGhosts(velocity(a), a, material);
  }
  {
    Field& gamma = fields_.get("gamma");
    gamma.updateGhosts();
    extrapolateBoundaryGhosts(gamma);
    auto g = gamma.readGhosted();
    const ConstFieldView heavy = g.view();
    const GhostedVelocity u(fields_);
    auto out = strain_rate.writeOwned();
    strainRateNorm(grid_.dimension(), {grid_.spacing(0), grid_.spacing(1), grid_.spacing(2)},
                   grid_.ownedCells(), u.views(), out.view(), &heavy);
  }
  if (hasWallFriction())
    for (int a = 0; a < grid_.dimension(); ++a) fillVelocityGhosts(velocity(a), a, boundaries_);
  last_property_stats_ = updatePhaseProperties(
      fields_.get("gamma"), phases_, fields_.get("density"), fields_.get("viscosity"), &strain_rate,
      &fields_.get("pressure"), pore_pressure_);
  if (hasWallViscosity()) updateWallViscosity();
}

bool TwoPhaseSolver::hasWallViscosity() const {
  for (const FaceFields& walls : wall_viscosity_)
    for (const auto& wall : walls)
      if (wall) return true;
  return false;
}

void TwoPhaseSolver::updateWallViscosity() {
  const int dim = grid_.dimension();
  Field& pressure = fields_.get("pressure");
  pressure.updateGhosts();
  extrapolateBoundaryGhosts(pressure);
  auto p = pressure.readGhosted();
  auto gamma = fields_.get("gamma").readGhosted();  // ghosts filled by updateCellProperties
  auto p_w = pore_pressure_->readGhosted();
  for (int normal = 0; normal < dim; ++normal)
    for (bool high : {false, true}) {
      const auto s = static_cast<std::size_t>(sideOf(normal, high, dim));
      const auto sn = static_cast<std::size_t>(normal);
      const int row = high ? grid_.cells(normal) - 1 : 0;  // the cells touching the wall
      const int inward = high ? -1 : 1;
      const double h = grid_.spacing(normal), gravity = gravity_[sn];
      // What one wall cell contributes: its pressure carried to the wall and the pore pressure
      // extrapolated linearly (exact for the air at rest).
      struct CellContact {
        double gamma, pressure, pore_pressure;
      };
      auto contactOf = [&](std::array<int, 3> cell) {
        CellContact c{};
        c.gamma = std::clamp(gamma(cell[0], cell[1], cell[2]), 0.0, 1.0);
        c.pressure = wallPressure(p(cell[0], cell[1], cell[2]),
                                  mixtureDensity(c.gamma, phases_.rho_heavy, phases_.rho_light),
                                  gravity, h, high);
        c.pore_pressure = p_w(cell[0], cell[1], cell[2]);
        if (grid_.cells(normal) > 1) {
          std::array<int, 3> next = cell;
          next[sn] += inward;
          c.pore_pressure = 1.5 * c.pore_pressure - 0.5 * p_w(next[0], next[1], next[2]);
        }
        return c;
      };
      for (int a = 0; a < dim; ++a) {
        const auto sa = static_cast<std::size_t>(a);
        Field* wall_field = wall_viscosity_[s][sa].get();
        if (!wall_field) continue;
        auto wall = wall_field->writeOwned();
        auto u = velocity(a).readOwned();
        forEachWallFace(
            grid_, *wall_field, normal, row, a,
            [&](int i, int j, int k, const std::array<int, 3>& left,
                const std::array<int, 3>& right) {
              const CellContact l = contactOf(left), r = contactOf(right);
              WallContact contact;
              contact.coverage = 0.5 * (l.gamma + r.gamma);
              contact.pressure = 0.5 * (l.pressure + r.pressure);
              contact.pore_pressure = 0.5 * (l.pore_pressure + r.pore_pressure);
              contact.shear_rate = std::abs(u(i, j, k)) / (0.5 * h);  // no-slip sides are at rest
              wall(i, j, k) = wallViscosity(*phases_.heavy_rheology, phases_.regularisation,
                                            contact, phases_.eta_light);
            });
      }
    }
}

void TwoPhaseSolver::prepareOutput() {
  if (!phases_.heavy_rheology) return;
  // Output diagnostics of the heavy phase (eqs 4.20, 4.22), only when a frame is written: I and
  // F = ‖τ‖ − μ p⁺ from the ‖D‖ of the last viscosity update and the pressure of the frame.
  auto shear = fields_.get("strain_rate").readOwned();
  auto p = fields_.get("pressure").readOwned();
  auto g = fields_.get("gamma").readOwned();
  auto inertial = fields_.get("inertial_number").writeOwned();
  auto yield = fields_.get("yield_function").writeOwned();
  std::optional<Field::Access<const double>> p_w;
  if (pore_pressure_) p_w.emplace(pore_pressure_->readOwned());
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const RheologyState state{shear(i, j, k), p(i, j, k), p_w ? (*p_w)(i, j, k) : 0.0, g(i, j, k)};
    const double eta =
        effectiveViscosity(*phases_.heavy_rheology, state, phases_.regularisation).eta;
    const RheologyDiagnostics d = rheologyDiagnostics(*phases_.heavy_rheology, state, eta);
    inertial(i, j, k) = d.inertial_number;
    yield(i, j, k) = d.yield_function;
  });
}

void TwoPhaseSolver::advectInterface(const StepContext& context) {
  VofSweepStats stats;
  if (porous_) {
    VolumeFractionTransport::Porosity porosity;
    porosity.cell = &porous_->cellPorosity();
    for (int a = 0; a < grid_.dimension(); ++a)
      porosity.face[static_cast<std::size_t>(a)] = &porous_->facePorosity(a);
    stats = transport_.advect(fields_, context.dt, context.step, &porosity);
  } else if (fluxConsistent()) {
    const std::array<Field*, 3> fluxes{face_mass_flux_[0].get(), face_mass_flux_[1].get(),
                                       face_mass_flux_[2].get()};
    stats = transport_.advect(fields_, context.dt, context.step, nullptr, &fluxes);
    finishFaceMassFluxes(context.dt);
    face_mass_flux_step_ = context.step;
  } else {
    stats = transport_.advect(fields_, context.dt, context.step);
  }
  // The water-volume balance (monitors boundary_inflow, clipped_volume): Σ n γ V changes by
  // exactly these two between steps (and by held_volume with a held level).
  const double volume = grid_.cellVolume();
  boundary_inflow_ += grid_.sum(stats.boundary_inflow) * volume;
  clipped_volume_ += grid_.sum(stats.clipped_volume) * volume;
}

void TwoPhaseSolver::correctForPorosityChange(const Field& new_cell_porosity) {
  // The sweeps moved n_old γ by the fluxes and by W&Y's c_c Δt ∇·(n_f u) = −c_c Δn (the
  // projection's source): put c_c Δn back, γ ← (n_old γ + c_c Δn)/n_new. A full cell (c_c = 1)
  // then stays full in its new pore volume, and Σ n γ V changes only by the boundary fluxes.
  // What leaves [0, 1] (a part-filled cell whose pores shrink) is clipped and counted.
  Field& gamma = fields_.get("gamma");
  double clipped = 0.0;
  {
    auto g = gamma.writeOwned();
    auto n_old = porous_->cellPorosity().readOwned();
    auto n_new = new_cell_porosity.readOwned();
    const ConstFieldView dilation = transport_.lastDilation();
    forEach(grid_.ownedCells(), [&](int i, int j, int k) {
      const double old_n = n_old(i, j, k), new_n = n_new(i, j, k);
      if (old_n == new_n) return;
      const double content = old_n * g(i, j, k) + dilation(i, j, k) * (new_n - old_n);
      const double value = content / new_n;
      const double bounded = std::clamp(value, 0.0, 1.0);
      clipped += new_n * (bounded - value);
      g(i, j, k) = bounded;
    });
  }
  gamma.updateGhosts();
  extrapolateBoundaryGhosts(gamma);
  clipped_volume_ += grid_.sum(clipped) * grid_.cellVolume();
}

bool TwoPhaseSolver::fluxConsistent() const {
  return config_.solver.momentum_advection == MomentumAdvection::VofFlux && !porous_;
}

void TwoPhaseSolver::finishFaceMassFluxes(double dt) {
  const double contrast = phases_.rho_heavy - phases_.rho_light;
  for (int a = 0; a < grid_.dimension(); ++a) {
    Field& flux = *face_mass_flux_[static_cast<std::size_t>(a)];
    {
      auto m = flux.writeOwned();
      auto u = velocity(a).readOwned();
      const double per_volume = contrast * grid_.spacing(a) / dt;
      forEach(flux.owned(), [&](int i, int j, int k) {
        m(i, j, k) = phases_.rho_light * u(i, j, k) + per_volume * m(i, j, k);
      });
    }
    flux.updateGhosts();
    extrapolateBoundaryGhosts(flux);
  }
}

double TwoPhaseSolver::faceDensityMismatch() const {
  double worst = 0.0;
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    auto rho_new = transported_density_[slot]->readOwned();
    auto rho = face_density_[slot]->readOwned();
    const int faces = grid_.cells(a);
    const bool periodic = grid_.periodic(a);
    forEach(face_density_[slot]->owned(), [&](int i, int j, int k) {
      const int index = a == 0 ? i : (a == 1 ? j : k);
      if (!periodic && (index == 0 || index == faces)) return;  // ρ_f is the inside cell's
      worst = std::max(worst, std::abs(rho_new(i, j, k) - rho(i, j, k)));
    });
  }
  return grid_.max(worst) / std::max(phases_.rho_heavy, phases_.rho_light);
}

void TwoPhaseSolver::computeFaceDensities(FaceFields& target) {
  const int dim = grid_.dimension();
  Field& gamma = fields_.get("gamma");
  gamma.updateGhosts();
  extrapolateBoundaryGhosts(gamma);
  auto g = gamma.readGhosted();
  for (int a = 0; a < dim; ++a) {
    Field& rho_f = *target[static_cast<std::size_t>(a)];
    auto rho = rho_f.writeOwned();
    // γ at the faces, the mean of the two cells (a boundary face takes its inside cell, which
    // its mirrored ghost would give anyway), then ρ(γ) in place.
    cellToFaceMean(a, grid_.cells(a), grid_.periodic(a), rho_f.owned(), g.view(), rho.view());
    double* values = rho.view().data();
    const std::size_t count = rho_f.owned().count();
    for (std::size_t p = 0; p < count; ++p)
      values[p] = mixtureDensity(values[p], phases_.rho_heavy, phases_.rho_light);
  }
}

void TwoPhaseSolver::advanceMomentum(const StepContext& context) {
  // The Coulomb caps from uⁿ: a wall that holds stays no-slip for this step.
  if (hasWallFriction()) updateWallFriction(context.dt);
  const int dim = grid_.dimension();
  const std::array<double, 3> spacing{grid_.spacing(0), grid_.spacing(1), grid_.spacing(2)};
  // Advection terms of all components from uⁿ (and ρ_fⁿ) before any component changes.
  const bool consistent = config_.solver.momentum_advection != MomentumAdvection::Velocity;
  {
    const GhostedVelocity u(fields_);
    const auto& views = u.views();
    for (int a = 0; a < dim; ++a) {
      const auto slot = static_cast<std::size_t>(a);
      auto momentum = advection_[slot]->writeOwned();
      if (fluxConsistent()) {
        if (face_mass_flux_step_ != context.step)
          throw std::logic_error(
              "two_phase: the flux-consistent momentum advection needs this step's VOF fluxes "
              "(run interface_advection before momentum)");
        auto mass = mass_divergence_[slot]->writeOwned();
        std::vector<Field::Access<const double>> fluxes;
        fluxes.reserve(static_cast<std::size_t>(dim));
        std::array<ConstFieldView, 3> flux_views{};
        for (int b = 0; b < dim; ++b) {
          fluxes.push_back(face_mass_flux_[static_cast<std::size_t>(b)]->readGhosted());
          flux_views[static_cast<std::size_t>(b)] = fluxes.back().view();
        }
        auto upwind = upwind_advection_[slot]->writeOwned();
        fluxConsistentMomentumAdvection(dim, a, spacing, advection_[slot]->owned(), views,
                                        flux_views, mass.view(), momentum.view(), upwind.view());
      } else if (consistent) {
        auto rho = old_face_density_[slot]->readGhosted();
        auto mass = mass_divergence_[slot]->writeOwned();
        if (porous_) {
          auto dilatation = transport_divergence_[slot]->writeOwned();
          massConsistentMomentumAdvection(dim, a, spacing, advection_[slot]->owned(), views,
                                          rho.view(), mass.view(), momentum.view(),
                                          dilatation.view());
        } else {
          massConsistentMomentumAdvection(dim, a, spacing, advection_[slot]->owned(), views,
                                          rho.view(), mass.view(), momentum.view());
        }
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
    if (porous_ && consistent) {
      // ∇·u ≠ 0 at the edges of the medium (∇·(n u) = 0): the advection in the convective form
      // of Wang et al.'s intrinsic momentum equation, ρ u·∇u — the mass-consistent fluxes less
      // their dilatation part ρ_f D (resp. ρ_f u D), so that water entering or leaving the pores
      // is neither compressed nor stretched (D = 0 to round-off elsewhere).
      auto dilatation = transport_divergence_[slot]->readOwned();
      forEach(velocity(a).owned(), [&](int i, int j, int k) {
        const double r = rho(i, j, k), d = dilatation(i, j, k);
        const double rho_new =
            std::clamp(r - context.dt * (mass(i, j, k) - r * d), rho_low, rho_high);
        u(i, j, k) =
            (r * u(i, j, k) - context.dt * (momentum(i, j, k) - r * u(i, j, k) * d)) / rho_new;
      });
      continue;
    }
    if (!consistent) {
      forEach(velocity(a).owned(),
              [&](int i, int j, int k) { u(i, j, k) -= context.dt * momentum(i, j, k); });
      continue;
    }
    if (fluxConsistent()) {
      // u* within the range of uⁿ around the face (numerics/momentum_advection.hpp); ρ_new kept
      // for the mismatch monitor.
      const GhostedVelocity old_velocity(fields_);  // uⁿ: the update writes the owned copy only
      const ConstFieldView un = old_velocity[a];
      auto upwind = upwind_advection_[slot]->readOwned();
      auto kept = transported_density_[slot]->writeOwned();
      long long fallbacks = 0;
      forEach(velocity(a).owned(), [&](int i, int j, int k) {
        const double rho_new =
            std::clamp(rho(i, j, k) - context.dt * mass(i, j, k), rho_low, rho_high);
        double lower = un(i, j, k), upper = lower;
        for (int b = 0; b < dim; ++b)
          for (const int side : {-1, 1}) {
            const double value = un(i + side * (b == 0), j + side * (b == 1), k + side * (b == 2));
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
      advection_fallbacks_ += grid_.sum(fallbacks);
      continue;
    }
    auto kept = transported_density_[slot]->writeOwned();
    forEach(velocity(a).owned(), [&](int i, int j, int k) {
      const double rho_new =
          std::clamp(rho(i, j, k) - context.dt * mass(i, j, k), rho_low, rho_high);
      u(i, j, k) = (rho(i, j, k) * u(i, j, k) - context.dt * momentum(i, j, k)) / rho_new;
      kept(i, j, k) = rho_new;
    });
  }
  for (int a = 0; a < dim; ++a) enforceWallNormalVelocity(velocity(a), a, boundaries_);
  computeFaceDensities(face_density_);
  if (consistent && !porous_) transported_density_stored_ = true;
  if (incremental_) {
    // Incremental pressure correction: the predictor carries Δt (g − ∇pⁿ/ρ_f) and the projection
    // solves for pⁿ⁺¹ − pⁿ. The weight that no pressure balances (along a slope, on a heap's
    // face) then meets the implicit viscous stresses in the same step, so a deposit below its
    // yield stress is held exactly instead of receiving g Δt each step.
    for (int a = 0; a < dim; ++a) {
      const double g = gravity_[static_cast<std::size_t>(a)];
      auto u = velocity(a).writeOwned();
      forEach(velocity(a).owned(), [&](int i, int j, int k) { u(i, j, k) += context.dt * g; });
    }
    updateProjectionCoefficients(context.dt);
    std::array<const Field*, 3> beta{beta_[0].get(), beta_[1].get(), beta_[2].get()};
    std::array<Field*, 3> u{nullptr, nullptr, nullptr};
    for (int a = 0; a < dim; ++a) u[static_cast<std::size_t>(a)] = &velocity(a);
    projectVelocity(beta, fields_.get("pressure"), u, boundaries_.sides, atmosphere_);
    for (int a = 0; a < dim; ++a) enforceWallNormalVelocity(velocity(a), a, boundaries_);
  } else if (projected_) {
    // Projected predictor: g Δt, then a full projection, so that the implicit viscous step acts
    // on a solenoidal velocity (the explicit transposed stress stays) that already carries the
    // weight no pressure balances: a heap below its yield stress meets it in the same step, as
    // with incremental. The projection after the viscous step then solves for the increment.
    addGravity(context.dt);
    applyBlockedFaces();
    predictor_pressure_iterations_ = solveProjection(context.dt, false);
  }
  for (int a = 0; a < dim; ++a) {
    const Field* source = momentum_source_[static_cast<std::size_t>(a)];
    if (!source) continue;
    auto u = velocity(a).writeOwned();
    auto f = source->readOwned();
    auto rho = face_density_[static_cast<std::size_t>(a)]->readOwned();
    forEach(velocity(a).owned(),
            [&](int i, int j, int k) { u(i, j, k) += context.dt * f(i, j, k) / rho(i, j, k); });
    enforceWallNormalVelocity(velocity(a), a, boundaries_);
  }
  if (phases_.heavy_rheology || phases_.eta_heavy > 0.0 || phases_.eta_light > 0.0)
    applyViscosity(context.dt);
  if (config_.gate) applyGateDrag(context.dt);
  if (gravityBeforeViscous()) {
    applyBlockedFaces();
    return;
  }
  // Gravity last, right before the projection that balances it: a fluid at rest then stays
  // exactly at rest. (Before the viscous step, g Δt would shear against the side walls, and its
  // non-solenoidal part would feed the explicit transposed stress, which is unstable at the
  // granular viscosity cap. The price: weight that no pressure balances, along a slope, reaches
  // the viscous stresses one step late, so a deposit at rest on a slope keeps the velocity
  // g sin θ Δt at the end of each step: a creep of order Δt.)
  addGravity(context.dt);
  applyBlockedFaces();
}

void TwoPhaseSolver::addGravity(double dt) {
  for (int a = 0; a < grid_.dimension(); ++a) {
    const double g = gravity_[static_cast<std::size_t>(a)];
    if (g == 0.0) continue;
    auto u = velocity(a).writeOwned();
    forEach(velocity(a).owned(), [&](int i, int j, int k) { u(i, j, k) += dt * g; });
    enforceWallNormalVelocity(velocity(a), a, boundaries_);
  }
}

void TwoPhaseSolver::updateProjectionCoefficients(double dt) {
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    auto b = beta_[slot]->writeOwned();
    auto rho = face_density_[slot]->readOwned();
    auto blocked = blocked_[slot]->readOwned();
    forEach(beta_[slot]->owned(), [&](int i, int j, int k) {
      b(i, j, k) = (1.0 - blocked(i, j, k)) * dt / rho(i, j, k);
    });
  }
}

void TwoPhaseSolver::applyBlockedFaces() {
  for (int a = 0; a < grid_.dimension(); ++a) {
    auto u = velocity(a).writeOwned();
    auto blocked = blocked_[static_cast<std::size_t>(a)]->readOwned();
    forEach(velocity(a).owned(),
            [&](int i, int j, int k) { u(i, j, k) *= 1.0 - blocked(i, j, k); });
  }
}

void TwoPhaseSolver::updateGate(double time) {
  const int vertical = grid_.dimension() - 1;
  const double h = grid_.spacing(vertical), bed = grid_.origin(vertical);
  gate_lip_ = gateLipHeight(config_.gate->motion, time);
  gate_lip_velocity_ = gateLipVelocity(config_.gate->motion, time);
  Field& cover = *blocked_[0];
  auto b = cover.writeOwned();
  forEach(cover.owned(), [&](int i, int j, int k) {
    const int row = vertical == 1 ? j : k;
    const double face_low = bed + row * h;
    b(i, j, k) = i == gate_face_ ? coveredFraction(bed + gate_lip_, face_low, face_low + h) : 0.0;
  });
}

void TwoPhaseSolver::applyGateDrag(double dt) {
  const int dim = grid_.dimension(), vertical = dim - 1;
  const double hx = grid_.spacing(0), hz = grid_.spacing(vertical), bed = grid_.origin(vertical);
  const int column = gate_face_ - 1;  // the cells touching the gate's upstream face
  Field& gamma = fields_.get("gamma");
  Field& pressure = fields_.get("pressure");
  for (Field* f : {&gamma, &pressure}) {
    f->updateGhosts();
    extrapolateBoundaryGhosts(*f);
  }
  auto g = gamma.readGhosted();
  auto p = pressure.readGhosted();
  std::optional<Field::Access<const double>> p_w;
  if (pore_pressure_) p_w.emplace(pore_pressure_->readGhosted());
  auto rho = face_density_[static_cast<std::size_t>(vertical)]->readOwned();
  Field& w_field = velocity(vertical);
  auto w = w_field.writeOwned();
  const int top = grid_.cells(vertical);
  // No viscosity floor here: η_min keeps the free surface from acting as water, but at the
  // gate's shear rate it would be a drag well above the yield stress and fling the surface
  // grains up with the gate.
  Regularisation unfloored = phases_.regularisation;
  unfloored.viscosity_min = 0.0;
  forEach(w_field.owned(), [&](int i, int j, int k) {
    const int row = vertical == 1 ? j : k;
    if (i != column || row == 0 || row == top) return;  // wall faces stay as they are
    const double z = bed + row * hz;
    const double cover = coveredFraction(bed + gate_lip_, z - 0.5 * hz, z + 0.5 * hz);
    if (cover <= 0.0) return;
    auto face_mean = [&](const auto& view) {
      return vertical == 1 ? 0.5 * (view(i, j - 1, k) + view(i, j, k))
                           : 0.5 * (view(i, j, k - 1) + view(i, j, k));
    };
    // The wall's viscosity at the wall's own shear rate |v_gate − w|/(h/2): a frictional heavy
    // phase then carries at most its yield stress μ p along the gate (it slides against the
    // gate rather than being lifted as a block), a Newtonian one its η.
    const double wall_shear = std::abs(gate_lip_velocity_ - w(i, j, k)) / (0.5 * hx);
    double eta_heavy = phases_.eta_heavy;
    if (phases_.heavy_rheology)
      eta_heavy = effectiveViscosity(
                      *phases_.heavy_rheology,
                      {wall_shear, face_mean(p), p_w ? face_mean(p_w->view()) : 0.0, face_mean(g)},
                      unfloored)
                      .eta;
    const double eta_face = mixtureViscosity(face_mean(g), eta_heavy, phases_.eta_light);
    const double coupling = cover * dt * 2.0 * eta_face / (rho(i, j, k) * hx * hx);
    w(i, j, k) = (w(i, j, k) + coupling * gate_lip_velocity_) / (1.0 + coupling);
  });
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
  // A Coulomb-slip wall lives in the implicit operator only.
  if (last_diffusion_number_ <= kExplicitViscosityLimit && !hasWallFriction() &&
      !hasWallViscosity()) {
    // Far inside forward Euler's stability bound (water and air): explicit, no linear solve.
    {
      const GhostedVelocity u(fields_);
      auto eta_view = eta.readGhosted();
      {
        auto inverse = inverse_viscosity_->writeGhosted();
        inverseViscosity(eta_view.view(), inverse.view());
      }
      auto inverse = inverse_viscosity_->readGhosted();
      for (int a = 0; a < dim; ++a) {
        Field& force = *advection_[static_cast<std::size_t>(a)];
        auto out = force.writeOwned();
        viscousForce(dim, a, spacing, force.owned(), u.views(), eta_view.view(), inverse.view(),
                     out.view());
      }
    }
    for (int a = 0; a < dim; ++a) {
      const auto slot = static_cast<std::size_t>(a);
      auto velocity_owned = velocity(a).writeOwned();
      auto force = advection_[slot]->readOwned();
      auto rho = face_density_[slot]->readOwned();
      forEach(velocity(a).owned(), [&](int i, int j, int k) {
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
  // The explicit transposed stress needs a solenoidal u*; the incremental predictor is not.
  last_viscous_iterations_ = viscous_solver_->solve(dt, eta, rho, u, blocked, !incremental_);
}

bool TwoPhaseSolver::hasWallFriction() const {
  for (const FaceFields& caps : wall_viscosity_cap_)
    for (const auto& cap : caps)
      if (cap) return true;
  return false;
}

void TwoPhaseSolver::updateWallFriction(double dt) {
  const int dim = grid_.dimension();
  Field& pressure = fields_.get("pressure");
  pressure.updateGhosts();
  extrapolateBoundaryGhosts(pressure);
  auto p = pressure.readGhosted();
  // Saturated grains rub on the bed with their effective normal stress p − χ p_w.
  std::optional<Field::Access<const double>> p_w;
  if (pore_pressure_) p_w.emplace(pore_pressure_->readGhosted());
  auto normalStress = [&](int i, int j, int k) {
    return p(i, j, k) - (p_w ? (*p_w)(i, j, k) : 0.0);
  };
  Field& viscosity = fields_.get("viscosity");
  viscosity.updateGhosts();
  auto eta = viscosity.readGhosted();
  for (int side = 0; side < 6; ++side) {
    const auto s = static_cast<std::size_t>(side);
    if (!config_.boundaries[s].friction_coefficient) continue;
    const double friction = *config_.boundaries[s].friction_coefficient;
    const int normal = wallAxis(side, dim);
    const auto sn = static_cast<std::size_t>(normal);
    const int row = side % 2 == 0 ? 0 : grid_.cells(normal) - 1;  // the cells touching the wall
    const double distance = 0.5 * grid_.spacing(normal);
    for (int a = 0; a < dim; ++a) {
      const auto sa = static_cast<std::size_t>(a);
      Field* cap_field = wall_viscosity_cap_[s][sa].get();
      if (!cap_field) continue;
      auto cap = cap_field->writeOwned();
      auto u = velocity(a).readOwned();
      forEachWallFace(
          grid_, *cap_field, normal, row, a,
          [&](int i, int j, int k, const std::array<int, 3>& left,
              const std::array<int, 3>& right) {
            // σ_n: the pressure on the wall, extrapolated linearly from the first two cell rows
            // (second order; the wall-cell value is half a cell too shallow), averaged over the two
            // cells the face lies between.
            const int inward = side % 2 == 0 ? 1 : -1;
            auto extrapolatedStress = [&](std::array<int, 3> cell) {
              const double first = normalStress(cell[0], cell[1], cell[2]);
              if (grid_.cells(normal) < 2) return first;
              cell[sn] += inward;
              return 1.5 * first - 0.5 * normalStress(cell[0], cell[1], cell[2]);
            };
            const double sigma = 0.5 * (extrapolatedStress(left) + extrapolatedStress(right));
            const double floor = phases_.regularisation.strain_rate_floor;
            if (!gravityBeforeViscous()) {
              // Gravity is added after the viscous step, so a block that the wall holds ends every
              // step with uⁿ = g_a Δt exactly: that kick is not slip (the wall must see 0 and stay
              // no-slip). A sliding block (uⁿ well away from the kick) uses uⁿ itself.
              const double kick = dt * gravity_[sa];
              const bool held = std::abs(u(i, j, k) - kick) < 0.5 * std::abs(kick);
              const double slip = held ? u(i, j, k) - kick : u(i, j, k);
              cap(i, j, k) = coulombWallViscosityCap(friction, sigma, slip, distance, floor);
              return;
            }
            // Stick or slip from the stress the wall carried in the last step, η_w |uⁿ|/(h/2) (η_w
            // the harmonic mean of the two wall cells, as the viscous operator's wall edge): below
            // μ_w σ the wall holds (no slip); above it the material slides with the friction
            // stress, the cap taken at the slip speed expected by the end of the step, |uⁿ| + |g_a|
            // Δt.
            const double eta_wall = harmonicFaceViscosity(eta(left[0], left[1], left[2]),
                                                          eta(right[0], right[1], right[2]));
            const double carried = eta_wall * std::abs(u(i, j, k)) / distance;
            if (carried <= coulombWallViscosityCap(friction, sigma, distance, distance, floor)) {
              cap(i, j, k) = std::numeric_limits<double>::max();
              return;
            }
            // Sliding: the friction stress μ_w σ through the cap at the slip speed of mid-step,
            // |uⁿ| + ½ |g_a| Δt (the slip changes by at most the along-wall g Δt in a step).
            const double slip = std::abs(u(i, j, k)) + 0.5 * std::abs(gravity_[sa]) * dt;
            cap(i, j, k) = coulombWallViscosityCap(friction, sigma, slip, distance, floor);
          });
    }
  }
}

void TwoPhaseSolver::project(const StepContext& context) {
  const int iterations = solveProjection(context.dt, incremental_ || projected_);
  last_pressure_iterations_ = iterations + (projected_ ? predictor_pressure_iterations_ : 0);
}

int TwoPhaseSolver::solveProjection(double dt, bool increment) {
  const int dim = grid_.dimension();
  std::array<const Field*, 3> beta{nullptr, nullptr, nullptr};
  std::array<Field*, 3> u{nullptr, nullptr, nullptr};
  std::array<const Field*, 3> u_read{nullptr, nullptr, nullptr};
  updateProjectionCoefficients(dt);
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    beta[slot] = beta_[slot].get();
    u[slot] = &velocity(a);
    u_read[slot] = &velocity(a);
  }
  if (porous_) applyPorousDrag(dt);
  refreshVelocityGhosts();
  // The incremental splitting solves for δp, which is 0 beyond open sides (pⁿ already holds the
  // atmosphere's value there).
  const AtmosphericPressure no_increment;
  const AtmosphericPressure& outside = increment ? no_increment : atmosphere_;
  if (porous_) {
    // Wang et al.: ∇·(n_f β ∇p) = ∇·(n_f u*), then u = u* − β ∇p (solvers/porous_medium.hpp).
    faceDivergence(grid_, porous_->weightedFlux(u_read), *divergence_);
    if (porosity_change_) {
      // A moving medium: ∇·(n_f u) = −Δn/Δt, the pore fluid fills the pore volume it gains.
      auto div = divergence_->writeOwned();
      auto change = porosity_change_->readOwned();
      forEach(grid_.ownedCells(),
              [&](int i, int j, int k) { div(i, j, k) += change(i, j, k) / dt; });
    }
    pressure_solver_->assemble(porous_->weightedCoefficient(beta), outside);
  } else {
    faceDivergence(grid_, u_read, *divergence_);
    pressure_solver_->assemble(beta, outside);
  }
  Field& pressure = fields_.get("pressure");
  int iterations = 0;
  if (increment) {
    GF_PETSC(VecSet(pressure_increment_->global(), 0.0));
    iterations = pressure_solver_->solve(*divergence_, *pressure_increment_);
    projectVelocity(beta, *pressure_increment_, u, boundaries_.sides);  // δp = 0 outside
    GF_PETSC(VecAXPY(pressure.global(), 1.0, pressure_increment_->global()));
  } else {
    iterations = pressure_solver_->solve(*divergence_, pressure);
    projectVelocity(beta, pressure, u, boundaries_.sides, atmosphere_);
  }
  refreshVelocityGhosts();
  return iterations;
}

std::vector<std::string> TwoPhaseSolver::outputFieldsFor(const CaseConfig& config) {
  std::vector<std::string> names{"gamma", "velocity", "pressure", "density", "viscosity"};
  if (phasePairOf(config).heavy_rheology)
    names.insert(names.end(), {"strain_rate", "inertial_number", "yield_function"});
  if (!config.porous.regions.empty() || config.porous.external)  // as the constructor decides
    names.insert(names.end(), {"porosity", "permeability", "porous_mask"});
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

std::map<std::string, long long> TwoPhaseSolver::runCounters() const {
  std::map<std::string, long long> counters;
  if (fluxConsistent()) counters["momentum_upwind_fallbacks"] = advection_fallbacks_;
  if (viscous_solver_)
    counters["viscous_multigrid_fallbacks"] = viscous_solver_->multigridFallbacks();
  return counters;
}

std::optional<double> TwoPhaseSolver::monitor(const std::string& name) const {
  if (name == "linear_iterations")
    return static_cast<double>(last_pressure_iterations_ + last_viscous_iterations_);
  if (name == "pressure_iterations") return static_cast<double>(last_pressure_iterations_);
  if (name == "viscous_diffusion_number") return last_diffusion_number_;
  if (name == "gate_lip" && config_.gate)
    return std::min(gate_lip_, grid_.cells(grid_.dimension() - 1) *
                                   grid_.spacing(grid_.dimension() - 1));  // capped once clear
  if (name == "held_volume") return porous_ ? porous_->heldVolume() : 0.0;
  if (name == "boundary_inflow") return boundary_inflow_;
  if (name == "clipped_volume") return clipped_volume_;
  if (name == "face_density_mismatch")
    return transported_density_stored_ ? faceDensityMismatch() : 0.0;
  if (name == "pressure_clipped_cells")
    return static_cast<double>(last_property_stats_.pressure_clipped);
  return std::nullopt;
}

}  // namespace granflow
