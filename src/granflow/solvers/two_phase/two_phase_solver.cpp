#include "granflow/solvers/two_phase/two_phase_solver.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/numerics/strain_rate.hpp"
#include "granflow/solvers/porous_medium.hpp"
#include "granflow/solvers/two_phase/modules/registry.hpp"
#include "granflow/solvers/two_phase/momentum_advection_form.hpp"
#include "granflow/solvers/two_phase/pressure_projection.hpp"
#include "granflow/solvers/two_phase/splitting_step.hpp"
#include "granflow/solvers/two_phase/viscous_step.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {

TwoPhaseSolver::TwoPhaseSolver(const CaseConfig& config, FieldSet& fields,
                               const std::string& options_prefix)
    : config_(config), state_(config, fields), transport_(fields.grid(), VofFluxScheme::Plic) {
  const int dim = state_.grid.dimension();
  for (const char* name : {"gamma", "density", "viscosity", "pressure"})
    fields.add(name, Location::cell());
  if (state_.phases.heavy_rheology)
    for (const char* name : {"strain_rate", "inertial_number", "yield_function"})
      fields.add(name, Location::cell());
  for (int a = 0; a < dim; ++a) fields.add(velocityFieldName(a, dim), Location::faceNormalTo(a));
  if (!config.porous.regions.empty() || config.porous.external)
    state_.porous = std::make_unique<PorousMedium>(config, fields, state_.phases);
  projection_ = std::make_unique<PressureProjection>(state_, options_prefix);
  splitting_ = makeSplittingStep(state_, *projection_);
  viscous_ =
      std::make_unique<ViscousStep>(state_, options_prefix, splitting_->explicitTransposedStress());
  advection_form_ = makeMomentumAdvectionForm(state_);
  for (auto& module : caseModules({state_, *projection_, *viscous_, *splitting_}))
    addModule(std::move(module));
}

TwoPhaseSolver::~TwoPhaseSolver() = default;

void TwoPhaseSolver::addModule(std::unique_ptr<TwoPhaseModule> module) {
  modules_.push_back(std::move(module));
}

std::vector<std::string> TwoPhaseSolver::stateFields() const {
  // The pressure is state too: it is the next solve's initial guess, so a restart needs it to
  // take exactly the same iterations.
  std::vector<std::string> names{"gamma", "pressure"};
  for (int a = 0; a < state_.grid.dimension(); ++a)
    names.push_back(velocityFieldName(a, state_.grid.dimension()));
  return names;
}

void TwoPhaseSolver::attach(StagePipeline& pipeline) {
  using namespace two_phase_slot;
  pipeline.add(
      "properties", "phase_properties", [this](const StepContext&) { updateProperties(); },
      kPhaseProperties);
  pipeline.add("interface_advection", "vof_plic",
               [this](const StepContext& c) { advectInterface(c); });
  pipeline.add(
      "momentum", "momentum_advection", [this](const StepContext& c) { advectMomentum(c); },
      kAdvection);
  if (splitting_->hasPredictor())
    pipeline.add(
        "momentum", "pressure_predictor",
        [this](const StepContext& c) { splitting_->predict(c.dt); }, kPredictor);
  const PhasePair& phases = state_.phases;
  if (phases.heavy_rheology || phases.eta_heavy > 0.0 || phases.eta_light > 0.0)
    pipeline.add(
        "momentum", "viscous", [this](const StepContext& c) { viscous_->apply(c.dt); }, kViscous);
  pipeline.add(
      "momentum", "body_forces", [this](const StepContext& c) { splitting_->finish(c.dt); },
      kBodyForces);
  pipeline.add("projection", "pressure_poisson", [this](const StepContext& c) { project(c); });
  if (state_.porous) state_.porous->attach(pipeline);
  for (const auto& module : modules_) module->attach(pipeline);
}

void TwoPhaseSolver::prepare(double time) {
  for (const auto& module : modules_) module->prepare(time);
  for (int a = 0; a < state_.grid.dimension(); ++a) state_.enforceWallNormalVelocity(a);
  state_.refreshVelocityGhosts();
  if (state_.phases.heavy_rheology) initialisePressure();
  updateProperties();
}

void TwoPhaseSolver::initialisePressure() {
  // Only a fresh start: a restart (or a user's program) brings its own pressure.
  Field& pressure = state_.fields.get("pressure");
  double norm = 0.0;
  GF_PETSC(VecNorm(pressure.global(), NORM_INFINITY, &norm));
  if (norm != 0.0) return;
  // The pressure that balances gravity in the initial state: project uⁿ + τ g (τ = 1 s; p does
  // not depend on it) and keep p, not the velocity.
  const int dim = state_.grid.dimension();
  std::array<std::unique_ptr<Field>, 3> saved;
  for (int a = 0; a < dim; ++a) {
    saved[static_cast<std::size_t>(a)] =
        std::make_unique<Field>(state_.grid, Location::faceNormalTo(a), "saved_velocity");
    saved[static_cast<std::size_t>(a)]->copyFrom(state_.velocity(a));
  }
  updateCellProperties();
  state_.computeFaceDensities(state_.face_density);
  const StepContext unit{0.0, 1.0, 0};
  for (int a = 0; a < dim; ++a) {
    const double g = state_.gravity[static_cast<std::size_t>(a)];
    auto u = state_.velocity(a).writeOwned();
    forEach(state_.velocity(a).owned(), [&](int i, int j, int k) { u(i, j, k) += g; });
  }
  for (int a = 0; a < dim; ++a) state_.enforceWallNormalVelocity(a);
  state_.applyBlockedFaces();
  project(unit);
  for (int a = 0; a < dim; ++a) state_.velocity(a).copyFrom(*saved[static_cast<std::size_t>(a)]);
  state_.refreshVelocityGhosts();
}

double TwoPhaseSolver::stableDt(double cfl) const {
  const Grid& grid = state_.grid;
  double rate = courantRate(state_.fields);
  if (state_.porous) rate = std::max(rate, state_.porous->porousCourantRate());
  double h_min = grid.spacing(0), g2 = 0.0;
  for (int a = 0; a < grid.dimension(); ++a) {
    h_min = std::min(h_min, grid.spacing(a));
    g2 += state_.gravity[static_cast<std::size_t>(a)] * state_.gravity[static_cast<std::size_t>(a)];
  }
  double dt = rate > 0.0 ? cfl / rate : config_.time.max_dt;
  // The interface moves explicitly under the implicit pressure: the grid's shortest gravity wave
  // (ω² ≈ |g| (2√2 − 2) / h in 2-D) is stable while ω Δt < 2, i.e. Δt < 2.2 sqrt(h / |g|).
  const double gravity_cfl = config_.time.gravity_wave_cfl.value_or(cfl);
  if (g2 > 0.0) dt = std::min(dt, gravity_cfl * std::sqrt(h_min / std::sqrt(g2)));
  for (const auto& module : modules_) dt = std::min(dt, module->stableDt(cfl));
  return dt;
}

void TwoPhaseSolver::updateProperties() {
  updateCellProperties();
  state_.computeFaceDensities(state_.old_face_density);
  for (int a = 0; a < state_.grid.dimension(); ++a) {
    Field& rho = *state_.old_face_density[static_cast<std::size_t>(a)];
    rho.updateGhosts();
    extrapolateBoundaryGhosts(rho);
  }
  if (state_.porous) state_.porous->prepareStep(state_.fields.get("viscosity"));
}

void TwoPhaseSolver::updateCellProperties() {
  FieldSet& fields = state_.fields;
  if (!state_.phases.heavy_rheology) {
    updatePhaseProperties(fields.get("gamma"), state_.phases, fields.get("density"),
                          fields.get("viscosity"));
    return;
  }
  // A granular heavy phase: η from ‖D‖ of uⁿ (ghosts fresh after the last projection) and pⁿ.
  Field& strain_rate = fields.get("strain_rate");
  const int dim = state_.grid.dimension();
  // Walls the strain rate sees otherwise than the flow (Coulomb slip); restored below.
  if (state_.strain_rate_sees_other_walls)
    for (int a = 0; a < dim; ++a)
      fillVelocityGhosts(state_.velocity(a), a, state_.strain_rate_boundaries);
  {
    Field& gamma = fields.get("gamma");
    gamma.updateGhosts();
    extrapolateBoundaryGhosts(gamma);
    auto g = gamma.readGhosted();
    const ConstFieldView heavy = g.view();
    const GhostedVelocity u(fields);
    auto out = strain_rate.writeOwned();
    const Grid& grid = state_.grid;
    strainRateNorm(dim, {grid.spacing(0), grid.spacing(1), grid.spacing(2)}, grid.ownedCells(),
                   u.views(), out.view(), &heavy);
  }
  if (state_.strain_rate_sees_other_walls)
    for (int a = 0; a < dim; ++a) fillVelocityGhosts(state_.velocity(a), a, state_.boundaries);
  last_property_stats_ = updatePhaseProperties(
      fields.get("gamma"), state_.phases, fields.get("density"), fields.get("viscosity"),
      &strain_rate, &fields.get("pressure"), state_.pore_pressure);
}

void TwoPhaseSolver::prepareOutput() {
  const PhasePair& phases = state_.phases;
  if (!phases.heavy_rheology) return;
  // Output diagnostics of the heavy phase (eqs 4.20, 4.22), only when a frame is written: I and
  // F = ‖τ‖ − μ p⁺ from the ‖D‖ of the last viscosity update and the pressure of the frame.
  FieldSet& fields = state_.fields;
  auto shear = fields.get("strain_rate").readOwned();
  auto p = fields.get("pressure").readOwned();
  auto g = fields.get("gamma").readOwned();
  auto inertial = fields.get("inertial_number").writeOwned();
  auto yield = fields.get("yield_function").writeOwned();
  std::optional<Field::Access<const double>> p_w;
  if (state_.pore_pressure) p_w.emplace(state_.pore_pressure->readOwned());
  forEach(state_.grid.ownedCells(), [&](int i, int j, int k) {
    const RheologyState cell{shear(i, j, k), p(i, j, k), p_w ? (*p_w)(i, j, k) : 0.0, g(i, j, k)};
    const double eta = effectiveViscosity(*phases.heavy_rheology, cell, phases.regularisation).eta;
    const RheologyDiagnostics d = rheologyDiagnostics(*phases.heavy_rheology, cell, eta);
    inertial(i, j, k) = d.inertial_number;
    yield(i, j, k) = d.yield_function;
  });
}

void TwoPhaseSolver::advectInterface(const StepContext& context) {
  VofSweepStats stats;
  FieldSet& fields = state_.fields;
  if (state_.porous) {
    VolumeFractionTransport::Porosity porosity;
    porosity.cell = &state_.porous->cellPorosity();
    for (int a = 0; a < state_.grid.dimension(); ++a)
      porosity.face[static_cast<std::size_t>(a)] = &state_.porous->facePorosity(a);
    stats = transport_.advect(fields, context.dt, context.step, &porosity);
  } else if (const std::array<Field*, 3>* fluxes = advection_form_->vofMassFluxes()) {
    // The form turns its fluxes into mass fluxes in place: an output of F takes a copy first.
    stats = transport_.advect(fields, context.dt, context.step, nullptr,
                              heavy_flux_output_ ? heavy_flux_output_ : fluxes);
    if (heavy_flux_output_)
      for (int a = 0; a < state_.grid.dimension(); ++a)
        (*fluxes)[static_cast<std::size_t>(a)]->copyFrom(
            *(*heavy_flux_output_)[static_cast<std::size_t>(a)]);
    advection_form_->acceptVofFluxes(context.dt, context.step);
  } else {
    stats = transport_.advect(fields, context.dt, context.step, nullptr, heavy_flux_output_);
  }
  // The water-volume balance (monitors boundary_inflow, clipped_volume): Σ n γ V changes by
  // exactly these two between steps (and by held_volume with a held level).
  const double volume = state_.grid.cellVolume();
  boundary_inflow_ += state_.grid.sum(stats.boundary_inflow) * volume;
  clipped_volume_ += state_.grid.sum(stats.clipped_volume) * volume;
}

void TwoPhaseSolver::correctForPorosityChange(const Field& new_cell_porosity) {
  // The sweeps moved n_old γ by the fluxes and by W&Y's c_c Δt ∇·(n_f u) = −c_c Δn (the
  // projection's source): put c_c Δn back, γ ← (n_old γ + c_c Δn)/n_new. A full cell (c_c = 1)
  // then stays full in its new pore volume, and Σ n γ V changes only by the boundary fluxes.
  // What leaves [0, 1] (a part-filled cell whose pores shrink) is clipped and counted.
  Field& gamma = state_.fields.get("gamma");
  double clipped = 0.0;
  {
    auto g = gamma.writeOwned();
    auto n_old = state_.porous->cellPorosity().readOwned();
    auto n_new = new_cell_porosity.readOwned();
    const ConstFieldView dilation = transport_.lastDilation();
    forEach(state_.grid.ownedCells(), [&](int i, int j, int k) {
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
  clipped_volume_ += state_.grid.sum(clipped) * state_.grid.cellVolume();
}

void TwoPhaseSolver::advectMomentum(const StepContext& context) {
  advection_form_->advance(context);
  for (int a = 0; a < state_.grid.dimension(); ++a) state_.enforceWallNormalVelocity(a);
  state_.computeFaceDensities(state_.face_density);  // of γⁿ⁺¹, for the rest of the step
}

void TwoPhaseSolver::project(const StepContext& context) {
  const int iterations = projection_->solve(context.dt, splitting_->solvesIncrement());
  last_pressure_iterations_ = iterations + splitting_->predictorIterations();
}

std::vector<std::string> TwoPhaseSolver::outputFieldsFor(const CaseConfig& config) {
  std::vector<std::string> names{"gamma", "velocity", "pressure", "density", "viscosity"};
  if (phasePairOf(config).heavy_rheology)
    names.insert(names.end(), {"strain_rate", "inertial_number", "yield_function"});
  if (!config.porous.regions.empty() || config.porous.external)  // as the constructor decides
    names.insert(names.end(), {"porosity", "permeability", "porous_mask"});
  return names;
}

std::map<std::string, long long> TwoPhaseSolver::runCounters() const {
  std::map<std::string, long long> counters = advection_form_->runCounters();
  counters["viscous_multigrid_fallbacks"] = viscous_->multigridFallbacks();
  return counters;
}

std::optional<double> TwoPhaseSolver::monitor(const std::string& name) const {
  const std::map<std::string, std::function<double()>> own{
      {"linear_iterations",
       [this] {
         return static_cast<double>(last_pressure_iterations_ + viscous_->lastIterations());
       }},
      {"pressure_iterations", [this] { return static_cast<double>(last_pressure_iterations_); }},
      {"viscous_diffusion_number", [this] { return viscous_->lastDiffusionNumber(); }},
      {"held_volume", [this] { return state_.porous ? state_.porous->heldVolume() : 0.0; }},
      {"boundary_inflow", [this] { return boundary_inflow_; }},
      {"clipped_volume", [this] { return clipped_volume_; }},
      {"face_density_mismatch", [this] { return advection_form_->faceDensityMismatch(); }},
      {"pressure_clipped_cells",
       [this] { return static_cast<double>(last_property_stats_.pressure_clipped); }},
  };
  if (const auto it = own.find(name); it != own.end()) return it->second();
  for (const auto& module : modules_) {
    const auto offered = module->monitors();
    if (const auto it = offered.find(name); it != offered.end()) return it->second();
  }
  return std::nullopt;
}

}  // namespace granflow
