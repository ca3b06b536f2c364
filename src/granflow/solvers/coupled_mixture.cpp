#include "granflow/solvers/coupled_mixture.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "granflow/core/diagnostics.hpp"
#include "granflow/core/regions.hpp"
#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/io/porous_surfaces.hpp"
#include "granflow/numerics/porous_drag.hpp"
#include "granflow/numerics/vof_advection.hpp"
#include "granflow/physics/dilatancy.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/physics/rheology.hpp"
#include "granflow/solvers/porous_medium.hpp"
#include "granflow/solvers/two_phase/modules/momentum_source.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {

namespace {

// Below this heavy fraction a cell's φ is not G/γ (round-off would make it anything).
constexpr double kEmptyCellVolume = 1e-9;

// The water's case: the pore water against the light phase, through a medium set from outside.
CaseConfig waterConfigOf(const CaseConfig& config) {
  const MixtureConfig& mixture = config.mixture;
  CaseConfig water = config;
  water.materials.clear();
  water.materials[mixture.water_material] = config.materials.at(mixture.water_material);
  water.materials[config.physics.light_material] =
      config.materials.at(config.physics.light_material);
  water.physics.heavy_material = mixture.water_material;
  water.regions = mixture.water_regions;
  for (RegionConfig& region : water.regions) region.material = mixture.water_material;
  for (std::size_t side = 0; side < 6; ++side) {
    BoundaryConfig& boundary = water.boundaries[side];
    // Coulomb slip is the grains' friction on the bed; the water slips (§6.3).
    if (boundary.friction_coefficient) boundary = {BoundaryKind::FreeSlipWall, std::nullopt};
    if (mixture.water_boundaries[side]) boundary = *mixture.water_boundaries[side];
  }
  water.porous = {};
  water.porous.external = true;
  water.solver.type = SolverType::TwoPhase;
  water.solver.pressure_splitting = PressureSplitting::Standard;
  water.mixture = {};
  return water;
}

// The velocity component along `axis` at the centre of `cell`: the mean of its two faces.
double cellVelocity(const GhostedVelocity& u, int axis, const GridIndex& cell) {
  return 0.5 * (at(u[axis], cell) + at(u[axis], shifted(cell, axis, 1)));
}

// The water's fields in the driver's set: its state under the names checkpoints and outputs
// know, the rest as water_<name>.
std::map<std::string, std::string> waterFieldNames(int dimension) {
  std::map<std::string, std::string> names{{"gamma", "water_gamma"}, {"pressure", "pore_pressure"}};
  for (int a = 0; a < dimension; ++a)
    names[velocityFieldName(a, dimension)] = "water_face_" + velocityFieldName(a, dimension);
  return names;
}

// |u| at the centre of `cell`.
double cellSpeed(const GhostedVelocity& u, int dimension, const GridIndex& cell) {
  double speed2 = 0.0;
  for (int a = 0; a < dimension; ++a) speed2 += cellVelocity(u, a, cell) * cellVelocity(u, a, cell);
  return std::sqrt(speed2);
}

// Index of the symmetric tensor component (a, b) among dim (dim + 1) / 2 stored ones.
int tensorSlot(int a, int b, int dimension) {
  if (a > b) std::swap(a, b);
  if (a == b) return a;
  return dimension == 2 ? 2 : (a == 0 ? 3 + (b - 1) : 5);
}

}  // namespace

CoupledMixtureSolver::CoupledMixtureSolver(const CaseConfig& config, FieldSet& fields)
    : config_(config),
      water_config_(waterConfigOf(config)),
      fields_(fields),
      water_fields_(fields, "water_", waterFieldNames(fields.grid().dimension())),
      grid_(fields.grid()),
      water_pipeline_(
          {"medium", "properties", "momentum", "projection", "interface_advection", "post_step"},
          "water_") {
  const MixtureConfig& m = config.mixture;
  composition_ = {m.solid_fraction, m.grain_density, config.materials.at(m.water_material).density};
  pores_ = {m.porosity_rest, m.permeability_rest, m.porosity_moving, m.permeability_moving,
            m.speed_threshold};
  mixture_ = std::make_unique<TwoPhaseSolver>(config_, fields_);
  water_ = std::make_unique<TwoPhaseSolver>(water_config_, water_fields_, "water_");
  const int dim = grid_.dimension();
  // Output-only companions of the water's state.
  for (const char* name :
       {"effective_pressure", "mixture_porosity", "mixture_permeability", "excess_pore_pressure"})
    fields_.add(name, Location::cell());
  for (int a = 0; a < dim; ++a) {
    const std::string axis = velocityFieldName(a, dim).substr(std::string("velocity").size());
    fields_.add("water_velocity" + axis, Location::cell());
  }
  grain_pore_pressure_ = std::make_unique<Field>(grid_, Location::cell(), "grain_pore_pressure");
  new_mask_ = std::make_unique<Field>(grid_, Location::cell(), "new_mask");
  new_porosity_ = std::make_unique<Field>(grid_, Location::cell(), "new_porosity");
  new_permeability_ = std::make_unique<Field>(grid_, Location::cell(), "new_permeability");
  new_cell_porosity_ = std::make_unique<Field>(grid_, Location::cell(), "new_cell_porosity");
  porosity_change_ = std::make_unique<Field>(grid_, Location::cell(), "porosity_change");
  for (int s = 0; s < dim * (dim + 1) / 2; ++s)
    stress_[static_cast<std::size_t>(s)] =
        std::make_unique<Field>(grid_, Location::cell(), "diffusion_stress");
  std::array<const Field*, 3> force{nullptr, nullptr, nullptr}, medium{nullptr, nullptr, nullptr};
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    slip_[slot] = std::make_unique<Field>(grid_, Location::cell(), "slip");
    diffusion_force_[slot] =
        std::make_unique<Field>(grid_, Location::faceNormalTo(a), "diffusion_force");
    medium_velocity_[slot] =
        std::make_unique<Field>(grid_, Location::faceNormalTo(a), "medium_velocity");
    force[slot] = diffusion_force_[slot].get();
    medium[slot] = medium_velocity_[slot].get();
  }
  mixture_->setPorePressure(grain_pore_pressure_.get());
  mixture_->addModule(
      std::make_unique<MomentumSource>(mixture_->state(), "diffusion_stress", force));
  water_->porousMedium()->setMediumVelocity(medium);
  water_->setPorosityChange(porosity_change_.get());
  if (m.dilatancy) {
    fields_.add("solid_fraction", Location::cell());
    fields_.add("dilatancy_tangent", Location::cell());
    for (int a = 0; a < dim; ++a) {
      const auto slot = static_cast<std::size_t>(a);
      grain_flux_fields_[slot] =
          std::make_unique<Field>(grid_, Location::faceNormalTo(a), "grain_flux");
      grain_flux_[slot] = grain_flux_fields_[slot].get();
    }
    mixture_->setHeavyFluxOutput(&grain_flux_);
    packing_volume_ = std::make_unique<Field>(grid_, Location::cell(), "packing_volume");
    packing_content_ = std::make_unique<Field>(grid_, Location::cell(), "packing_content");
  }
  gate_x_ = config.gate ? config.gate->position : 0.0;
  gate_face_ = static_cast<int>(std::lround((gate_x_ - grid_.origin(0)) / grid_.spacing(0)));
}

CoupledMixtureSolver::~CoupledMixtureSolver() = default;

bool CoupledMixtureSolver::setInitialState(double) {
  fillInitialFraction(fields_.get("gamma"), config_.regions, config_.physics.heavy_material);
  fillInitialFraction(fields_.get("water_gamma"), water_config_.regions,
                      water_config_.physics.heavy_material);
  if (config_.mixture.dilatancy) fields_.get("solid_fraction").fill(config_.mixture.solid_fraction);
  return true;
}

std::vector<std::string> CoupledMixtureSolver::stateFields() const {
  std::vector<std::string> names = mixture_->stateFields();
  names.insert(names.end(), {"water_gamma", "pore_pressure"});
  for (int a = 0; a < grid_.dimension(); ++a)
    names.push_back("water_face_" + velocityFieldName(a, grid_.dimension()));
  if (config_.mixture.dilatancy) names.push_back("solid_fraction");
  return names;
}

void CoupledMixtureSolver::attach(StagePipeline& pipeline) {
  if (!config_.mixture.hold_grains) {
    pipeline.add("properties", "mixture_exchange",
                 [this](const StepContext&) { exchangeToMixture(); });
    mixture_->attach(pipeline);
    if (config_.mixture.dilatancy) {
      pipeline.add(
          "properties", "dilatancy_law",
          [this](const StepContext& c) { advanceSolidFraction(c.dt); },
          two_phase_slot::kPhaseProperties + 1);  // after ‖Dⁿ‖ and with χ p_wⁿ
      pipeline.add(
          "interface_advection", "grain_packing_start",
          [this](const StepContext&) { startCarrying(); }, -1);  // before vof_plic
      pipeline.add(
          "interface_advection", "grain_packing",
          [this](const StepContext& c) { carrySolidFraction(c); }, 1);  // after vof_plic
    }
  }
  attachWater();
  pipeline.addNested("post_step", "pore_water", water_pipeline_);
}

void CoupledMixtureSolver::attachWater() {
  StagePipeline& water = water_pipeline_;
  if (!config_.mixture.hold_grains)  // held grains: u_s = 0
    water.add("medium", "grain_velocity", [this](const StepContext&) { computeGrainVelocity(); });
  water.add("medium", "new_medium", [this](const StepContext&) { computeNewMedium(); });
  water_->attach(water);  // the water's properties see the medium of tⁿ
  water.add(
      "properties", "pore_volume_change",
      [this](const StepContext&) {
        auto n_new = new_cell_porosity_->readOwned();
        auto n_old = water_->porousMedium()->cellPorosity().readOwned();
        auto change = porosity_change_->writeOwned();
        forEach(grid_.ownedCells(),
                [&](int i, int j, int k) { change(i, j, k) = n_new(i, j, k) - n_old(i, j, k); });
      },
      two_phase_slot::kPhaseProperties + 1);
  water.add("post_step", "pore_volume_correction",
            [this](const StepContext&) { finishWaterStep(); });
}

void CoupledMixtureSolver::prepare(double time) {
  mixture_->prepare(time);
  computeMedium(water_fields_.get("porous_mask"), water_fields_.get("drag_porosity"),
                water_fields_.get("permeability"));
  GF_PETSC(VecSet(water_fields_.get("porosity").global(), 1.0 - composition_.solid_fraction));
  refreshMediumGhosts();
  water_->prepare(time);
  water_->initialisePressure();
  exchangeToMixture();
  mixture_->updateProperties();
}

double CoupledMixtureSolver::stableDt(double cfl) const {
  return std::min(mixture_->stableDt(cfl), water_->stableDt(cfl));
}

void CoupledMixtureSolver::computeMedium(Field& mask, Field& porosity, Field& permeability) const {
  const int dim = grid_.dimension();
  const GhostedVelocity u(fields_);
  auto g = fields_.get("gamma").readOwned();
  auto m = mask.writeOwned();
  auto n = porosity.writeOwned();
  auto k = permeability.writeOwned();
  const std::optional<DilatancyConfig>& dilatancy = config_.mixture.dilatancy;
  std::optional<Field::Access<const double>> phi;  // the packing, when k follows it
  if (dilatancy && dilatancy->permeability == DilatancyConfig::Permeability::CarmanKozeny)
    phi.emplace(fields_.get("solid_fraction").readOwned());
  forEach(grid_.ownedCells(), [&](int i, int j, int kk) {
    m(i, j, kk) = std::clamp(g(i, j, kk), 0.0, 1.0);
    if (phi) {
      n(i, j, kk) = 1.0 - (*phi)(i, j, kk);
      k(i, j, kk) = carmanKozenyPermeability(dilatancy->grain_diameter, (*phi)(i, j, kk));
      return;
    }
    const PoreState pores = poreStateAt(pores_, cellSpeed(u, dim, {i, j, kk}));
    n(i, j, kk) = pores.porosity;
    k(i, j, kk) = pores.permeability;
  });
}

void CoupledMixtureSolver::advanceSolidFraction(double dt) {
  const DilatancyConfig& dilatancy = *config_.mixture.dilatancy;
  const DilatancyLaw& law = dilatancy.law;
  const double fluid_viscosity = config_.materials.at(config_.mixture.water_material).viscosity;
  const bool inertial = law.regime != DilatancyRegime::Viscous;
  auto g = fields_.get("gamma").readOwned();
  auto shear = fields_.get("strain_rate").readOwned();
  auto p = fields_.get("pressure").readOwned();
  auto p_grain = grain_pore_pressure_->readOwned();
  auto phi = fields_.get("solid_fraction").writeOwned();
  auto tangent = fields_.get("dilatancy_tangent").writeOwned();
  // The friction of this step's η (phase_properties just wrote it from ‖Dⁿ‖, pⁿ, χ p_wⁿ) takes
  // tan ψ of φⁿ: μ → max(μ + tan ψ, 0) in the cells where tan ψ ≠ 0, the same η otherwise.
  const PhasePair& phases = mixture_->state().phases;
  auto eta = fields_.get("viscosity").writeOwned();
  double change = 0.0;  // Σ γ Δφ: the grain volume the law adds (the mixture keeps its volume)
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    if (g(i, j, k) <= 0.0) {  // no grains here: nothing to dilate
      tangent(i, j, k) = 0.0;
      return;
    }
    const double rate = shear(i, j, k);
    const double p_eff = p(i, j, k) - p_grain(i, j, k);  // as the rheology's (eq 6.7)
    const double viscous = viscousNumber(fluid_viscosity, rate, p_eff);
    const double inertia =
        inertial ? inertialNumber(rate, p_eff, dilatancy.grain_diameter, composition_.grain_density)
                 : 0.0;
    const double phi_eq = equilibriumSolidFraction(law, shearNumber(law, inertia, viscous));
    tangent(i, j, k) = dilatancyAngleTangent(law, phi(i, j, k), phi_eq);
    if (tangent(i, j, k) != 0.0 && phases.heavy_rheology) {  // K = 0: η untouched, bit for bit
      const RheologyResult heavy = effectiveViscosity(
          *phases.heavy_rheology, {rate, p(i, j, k), p_grain(i, j, k), g(i, j, k)},
          phases.regularisation, tangent(i, j, k));
      eta(i, j, k) = mixtureViscosity(g(i, j, k), heavy.eta, phases.eta_light);
    }
    const double relaxed =
        relaxedSolidFraction(phi(i, j, k), phi_eq, law.dilatancy_coefficient * rate, dt);
    change += g(i, j, k) * (relaxed - phi(i, j, k));
    phi(i, j, k) = relaxed;
  });
  law_grain_change_ += grid_.sum(change) * grid_.cellVolume();
}

void CoupledMixtureSolver::startCarrying() {
  // γⁿ and the grain content's excess over the case's packing, γⁿ (φⁿ − φs), before the mixture's
  // sweeps overwrite γ (the excess: a uniform φs stays φs bit for bit, and no cancellation).
  packing_volume_->copyFrom(fields_.get("gamma"));
  auto g = fields_.get("gamma").readOwned();
  auto phi = fields_.get("solid_fraction").readOwned();
  auto content = packing_content_->writeOwned();
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    content(i, j, k) = g(i, j, k) * (phi(i, j, k) - composition_.solid_fraction);
  });
}

void CoupledMixtureSolver::carrySolidFraction(const StepContext& context) {
  // The grain content G = γ (φ − φs) replays the mixture's split sweeps
  // (numerics/vof_advection.hpp) in their order, each with the fluxes F that sweep moved (the
  // only sweep that touches the faces of its axis): per sweep, cell i's
  //   G ← G − Σ_out |F| e_i + Σ_in |F| e_donor + c_c ΔC eⁿ_i,   γ ← γ − Σ_out |F| + Σ_in |F| + c_c
  //   ΔC
  // with e = G/γ (= φ − φs) of the sweep's start on each face's donor (the same number on both
  // sides of the face, so Σ G moves only through the boundary) and Weymouth & Yue's dilation term
  // c_c ΔC carrying eⁿ (summed over the sweeps it is c_c Δt ∇_h·u ≈ 0, as for γ).
  // φⁿ⁺¹ = φs + G/γⁿ⁺¹.
  const int dim = grid_.dimension();
  const IndexBox& cells = grid_.ownedCells();
  const double reference = composition_.solid_fraction;
  Field& phi_field = fields_.get("solid_fraction");
  std::vector<double> dilation(cells.count());
  {
    auto g = packing_volume_->readOwned();
    computeDilationIndicator(cells, g.view(), FieldView(dilation.data(), cells));
  }
  const ConstFieldView c_c(dilation.data(), cells);
  const GhostedVelocity u(fields_);  // uⁿ, the sweeps' (ghosts fresh)
  phi_field.updateGhosts();
  extrapolateBoundaryGhosts(phi_field);
  const auto order = vofSweepOrder(context.step, dim);
  for (int s = 0; s < dim; ++s) {
    const int axis = order[static_cast<std::size_t>(s)];
    Field& flux_field = *grain_flux_[static_cast<std::size_t>(axis)];
    flux_field.updateGhosts();  // the high face of the last owned cell may be the next rank's
    for (Field* f : {packing_volume_.get(), packing_content_.get()}) {
      f->updateGhosts();
      extrapolateBoundaryGhosts(*f);
    }
    auto volume = packing_volume_->readGhosted();
    auto content = packing_content_->readGhosted();
    auto phi_start = phi_field.readGhosted();  // φⁿ (after the law)
    // φ − φs of a donor cell at this sweep's start; a cell with next to no mixture keeps φⁿ's.
    const auto donorExcess = [&](const GridIndex& cell) {
      const double v = at(volume.view(), cell);
      return v > kEmptyCellVolume
                 ? std::clamp(at(content.view(), cell) / v, -reference, 1.0 - reference)
                 : at(phi_start.view(), cell) - reference;
    };
    auto flux = flux_field.readGhosted();
    const ConstFieldView& f = flux.view();
    const double courant = context.dt / grid_.spacing(axis);
    std::vector<double> new_volume(cells.count()), new_content(cells.count());
    const FieldView next_volume(new_volume.data(), cells), next_content(new_content.data(), cells);
    forEach(cells, [&](int i, int j, int k) {
      const GridIndex cell{i, j, k}, up = shifted(cell, axis, 1);
      const double low = at(f, cell), high = at(f, up);
      const double own = donorExcess(cell);
      // Through the low face: in from the cell below if F > 0, out of this one if F < 0.
      const double low_excess = low > 0.0 ? donorExcess(shifted(cell, axis, -1)) : own;
      const double high_excess = high < 0.0 ? donorExcess(up) : own;
      const double swelling =
          c_c(i, j, k) * courant * (at(u[axis], up) - at(u[axis], cell));  // W&Y's c_c ΔC
      next_volume(i, j, k) = at(volume.view(), cell) + low - high + swelling;
      next_content(i, j, k) = at(content.view(), cell) + low * low_excess - high * high_excess +
                              swelling * (at(phi_start.view(), cell) - reference);
    });
    auto v_out = packing_volume_->writeOwned();
    auto g_out = packing_content_->writeOwned();
    forEach(cells, [&](int i, int j, int k) {
      v_out(i, j, k) = next_volume(i, j, k);
      g_out(i, j, k) = next_content(i, j, k);
    });
  }
  // φⁿ⁺¹ from the mixture's own γⁿ⁺¹ (its sweeps clip round-off to [0, 1]).
  auto g = fields_.get("gamma").readOwned();
  auto content = packing_content_->readOwned();
  auto phi = phi_field.writeOwned();
  forEach(cells, [&](int i, int j, int k) {
    if (g(i, j, k) > kEmptyCellVolume)
      phi(i, j, k) =
          reference + std::clamp(content(i, j, k) / g(i, j, k), -reference, 1.0 - reference);
  });
}

double CoupledMixtureSolver::grainVolume() const {
  const double fixed = composition_.solid_fraction * heavyVolume(fields_.get("gamma"));
  if (!config_.mixture.dilatancy) return fixed;
  // Σ γ φ V as φs Σ γ V + Σ γ (φ − φs) V: exactly the fixed packing's number while φ ≡ φs.
  auto g = fields_.get("gamma").readOwned();
  auto phi = fields_.get("solid_fraction").readOwned();
  double change = 0.0;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    change += g(i, j, k) * (phi(i, j, k) - composition_.solid_fraction);
  });
  return fixed + grid_.sum(change) * grid_.cellVolume();
}

void CoupledMixtureSolver::exchangeToMixture() {
  {
    auto p_w = water_fields_.get("pressure").readOwned();
    auto s = water_fields_.get("gamma").readOwned();
    auto out = grain_pore_pressure_->writeOwned();
    // The air in the unsaturated pores: the mixture solver's (its light phase at rest).
    const Field* air_field = mixture_->airPorePressure();
    std::optional<Field::Access<const double>> air;
    if (air_field) air.emplace(air_field->readOwned());
    forEach(grid_.ownedCells(), [&](int i, int j, int k) {
      out(i, j, k) = porePressureOnGrains(p_w(i, j, k), s(i, j, k), air ? (*air)(i, j, k) : 0.0);
    });
  }
  grain_pore_pressure_->updateGhosts();
  extrapolateBoundaryGhosts(*grain_pore_pressure_);
  computeDiffusionForce();
}

void CoupledMixtureSolver::computeDiffusionForce() {
  const int dim = grid_.dimension();
  const IndexBox& cells = grid_.ownedCells();
  {
    const GhostedVelocity u_m(fields_);
    const GhostedVelocity u_w(water_fields_);
    std::vector<Field::Access<double>> w;
    for (int a = 0; a < dim; ++a) w.push_back(slip_[static_cast<std::size_t>(a)]->writeOwned());
    auto g = fields_.get("gamma").readOwned();
    auto s = water_fields_.get("gamma").readOwned();
    std::vector<Field::Access<double>> t;
    for (int c = 0; c < dim * (dim + 1) / 2; ++c)
      t.push_back(stress_[static_cast<std::size_t>(c)]->writeOwned());
    forEach(cells, [&](int i, int j, int k) {
      const GridIndex cell{i, j, k};
      std::array<double, 3> slip{0, 0, 0};
      for (int a = 0; a < dim; ++a) {
        const auto sa = static_cast<std::size_t>(a);
        slip[sa] = cellVelocity(u_m, a, cell) - cellVelocity(u_w, a, cell);
        w[sa](i, j, k) = slip[sa];
      }
      // T′ = −C (u − u_w)(u − u_w) where the cell holds saturated mixture (6.3 with 6.5).
      const double coefficient =
          std::clamp(g(i, j, k), 0.0, 1.0) * diffusionStressCoefficient(composition_, s(i, j, k));
      for (int a = 0; a < dim; ++a)
        for (int b = a; b < dim; ++b)
          t[static_cast<std::size_t>(tensorSlot(a, b, dim))](i, j, k) =
              -coefficient * slip[static_cast<std::size_t>(a)] * slip[static_cast<std::size_t>(b)];
    });
  }
  for (int c = 0; c < dim * (dim + 1) / 2; ++c) {
    Field& component = *stress_[static_cast<std::size_t>(c)];
    component.updateGhosts();
    extrapolateBoundaryGhosts(component);
  }
  std::vector<Field::Access<const double>> t;
  for (int c = 0; c < dim * (dim + 1) / 2; ++c)
    t.push_back(stress_[static_cast<std::size_t>(c)]->readGhosted());
  for (int a = 0; a < dim; ++a) {
    const auto sa = static_cast<std::size_t>(a);
    Field& force_field = *diffusion_force_[sa];
    auto force = force_field.writeOwned();
    const int last = grid_.cells(a);
    forEach(force_field.owned(), [&](int i, int j, int k) {
      const GridIndex face{i, j, k};
      // Wall faces carry no momentum flux; the force acts on the faces inside.
      if (!grid_.periodic(a) && (face[sa] == 0 || face[sa] == last)) {
        force(i, j, k) = 0.0;
        return;
      }
      const GridIndex right = face, left = shifted(face, a, -1);
      const ConstFieldView& normal = t[static_cast<std::size_t>(tensorSlot(a, a, dim))].view();
      double f = (at(normal, right) - at(normal, left)) / grid_.spacing(a);
      for (int b = 0; b < dim; ++b) {
        if (b == a) continue;
        const ConstFieldView& shear = t[static_cast<std::size_t>(tensorSlot(a, b, dim))].view();
        // ∂T_ab/∂x_b at the face: central difference of the two cells' means across b.
        const double upper = at(shear, shifted(right, b, 1)) + at(shear, shifted(left, b, 1));
        const double lower = at(shear, shifted(right, b, -1)) + at(shear, shifted(left, b, -1));
        f += (upper - lower) / (4.0 * grid_.spacing(b));
      }
      force(i, j, k) = f;
    });
  }
}

void CoupledMixtureSolver::computeGrainVelocity() {
  const int dim = grid_.dimension();
  Field& saturation = water_fields_.get("gamma");
  saturation.updateGhosts();
  extrapolateBoundaryGhosts(saturation);
  auto s = saturation.readGhosted();
  for (int a = 0; a < dim; ++a) {
    const auto sa = static_cast<std::size_t>(a);
    Field& vp = *medium_velocity_[sa];
    {
      auto out = vp.writeOwned();
      // S at the faces first (the mean of the two cells), then u_s from (6.5) in place.
      cellToFaceMean(a, grid_.cells(a), grid_.periodic(a), vp.owned(), s.view(), out.view());
      auto u_m = fields_.get(velocityFieldName(a, dim)).readOwned();
      auto u_w = water_fields_.get(velocityFieldName(a, dim)).readOwned();
      forEach(vp.owned(), [&](int i, int j, int k) {
        out(i, j, k) = grainVelocity(composition_, u_m(i, j, k), u_w(i, j, k), out(i, j, k));
      });
    }
  }
}

void CoupledMixtureSolver::computeNewMedium() {
  computeMedium(*new_mask_, *new_porosity_, *new_permeability_);
  // The pore volume is the mixture's water fraction 1 − φs (the mixture does not dilate); the
  // porosity of the moving grains (§6.3) acts in the drag only.
  auto m = new_mask_->readOwned();
  auto out = new_cell_porosity_->writeOwned();
  const double pore_fraction = 1.0 - composition_.solid_fraction;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    out(i, j, k) = effectiveCellPorosity(m(i, j, k), pore_fraction);
  });
}

void CoupledMixtureSolver::finishWaterStep() {
  // The interface advection ran with uⁿ⁺¹, whose divergence holds the pore change.
  water_->correctForPorosityChange(*new_cell_porosity_);
  water_fields_.get("porous_mask").copyFrom(*new_mask_);
  water_fields_.get("drag_porosity").copyFrom(*new_porosity_);
  water_fields_.get("permeability").copyFrom(*new_permeability_);
  refreshMediumGhosts();
}

void CoupledMixtureSolver::refreshMediumGhosts() {
  for (const char* name : {"porous_mask", "porosity", "drag_porosity", "permeability"})
    water_fields_.get(name).updateGhosts();
}

double CoupledMixtureSolver::mixtureMaxSpeed() const {
  const int dim = grid_.dimension();
  const GhostedVelocity u(fields_);
  auto g = fields_.get("gamma").readOwned();
  double fastest = 0.0;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    if (g(i, j, k) > 0.5) fastest = std::max(fastest, cellSpeed(u, dim, {i, j, k}));
  });
  return grid_.max(fastest);
}

double CoupledMixtureSolver::waterVolume() const {
  return poreVolume(water_fields_);
}

std::array<double, 2> CoupledMixtureSolver::sideVolumes() const {
  auto g = fields_.get("gamma").readOwned();
  double upstream = 0.0, downstream = 0.0;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    (grid_.cellCentre(0, i) < gate_x_ ? upstream : downstream) += g(i, j, k);
  });
  return {grid_.sum(upstream) * grid_.cellVolume(), grid_.sum(downstream) * grid_.cellVolume()};
}

namespace {
// Σ n_f γ_f u h_⊥ through the x-faces of index `face` (m³/s; m²/s in 2-D): the volume flux of
// the fluid of fraction γ through that section, γ_f the mean of the two cells (ghosts fresh) and
// n_f that of their effective porosities when the set has a medium (Wang's intrinsic u), else 1.
double sectionDischarge(const FieldSet& fields, int face) {
  const Grid& grid = fields.grid();
  const int dim = grid.dimension();
  auto g = fields.get("gamma").readGhosted();
  auto u = fields.get(velocityFieldName(0, dim)).readOwned();
  const bool porous = fields.has("porous_mask");
  std::optional<Field::Access<const double>> mask, porosity;
  if (porous) {
    mask.emplace(fields.get("porous_mask").readGhosted());
    porosity.emplace(fields.get("porosity").readGhosted());
  }
  double flux = 0.0;
  forEach(fields.get(velocityFieldName(0, dim)).owned(), [&](int i, int j, int k) {
    if (i != face) return;
    double n = 1.0;
    if (porous)
      n = 0.5 * (effectiveCellPorosity((*mask)(i - 1, j, k), (*porosity)(i - 1, j, k)) +
                 effectiveCellPorosity((*mask)(i, j, k), (*porosity)(i, j, k)));
    flux += n * 0.5 * (g(i - 1, j, k) + g(i, j, k)) * u(i, j, k);
  });
  return grid.sum(flux) * grid.cellVolume() / grid.spacing(0);
}
}  // namespace

std::map<std::string, long long> CoupledMixtureSolver::runCounters() const {
  std::map<std::string, long long> counters = mixture_->runCounters();
  for (const auto& [key, count] : water_->runCounters()) counters["water_" + key] = count;
  return counters;
}

std::optional<double> CoupledMixtureSolver::monitor(const std::string& name) const {
  // The discharge of the fluid of `set` through the gate's section (0 with the gate outside).
  const auto gateDischarge = [this](const FieldSet& set) {
    if (gate_face_ <= 0 || gate_face_ >= grid_.cells(0)) return 0.0;
    return sectionDischarge(set, gate_face_);  // the ghosts of γ and the medium are fresh
  };
  const std::map<std::string, std::function<std::optional<double>()>> own{
      {"pore_water_volume", [this] { return waterVolume(); }},
      {"grain_volume", [this] { return grainVolume(); }},
      {"dilatancy_grain_change", [this] { return law_grain_change_; }},
      {"water_boundary_inflow", [this] { return water_->monitor("boundary_inflow"); }},
      {"water_clipped_volume", [this] { return water_->monitor("clipped_volume"); }},
      {"water_linear_iterations", [this] { return water_->monitor("linear_iterations"); }},
      {"mixture_max_speed", [this] { return mixtureMaxSpeed(); }},
      {"upstream_volume", [this] { return sideVolumes()[0]; }},
      {"downstream_volume", [this] { return sideVolumes()[1]; }},
      {"gate_discharge", [&] { return gateDischarge(fields_); }},
      {"water_gate_discharge", [&] { return gateDischarge(water_fields_); }},
  };
  if (const auto it = own.find(name); it != own.end()) return it->second();
  return mixture_->monitor(name);
}

std::vector<std::string> CoupledMixtureSolver::outputFieldsFor(const CaseConfig& config) {
  std::vector<std::string> names = TwoPhaseSolver::outputFieldsFor(config);  // as mixture_
  names.insert(names.end(),
               {"water_gamma", "pore_pressure", "effective_pressure", "mixture_porosity",
                "mixture_permeability", "water_velocity", "excess_pore_pressure"});
  if (config.mixture.dilatancy) names.insert(names.end(), {"solid_fraction", "dilatancy_tangent"});
  return names;
}

void CoupledMixtureSolver::prepareOutput() {
  mixture_->prepareOutput();
  const int dim = grid_.dimension();
  {
    auto p = fields_.get("pressure").readOwned();
    auto grain = grain_pore_pressure_->readOwned();
    auto out = fields_.get("effective_pressure").writeOwned();
    forEach(grid_.ownedCells(),
            [&](int i, int j, int k) { out(i, j, k) = p(i, j, k) - grain(i, j, k); });
  }
  writeExcessPorePressure(fields_.get("excess_pore_pressure"));
  fields_.get("mixture_porosity").copyFrom(water_fields_.get("drag_porosity"));
  fields_.get("mixture_permeability").copyFrom(water_fields_.get("permeability"));
  const GhostedVelocity u_w(water_fields_);
  for (int a = 0; a < dim; ++a) {
    const std::string axis = velocityFieldName(a, dim).substr(std::string("velocity").size());
    auto out = fields_.get("water_velocity" + axis).writeOwned();
    forEach(grid_.ownedCells(), [&](int i, int j, int k) {
      const GridIndex cell{i, j, k};
      out(i, j, k) = cellVelocity(u_w, a, cell);
    });
  }
}

void CoupledMixtureSolver::writeExcessPorePressure(Field& out) const {
  // The water at rest under its column's free surface z_s (io/porous_surfaces.hpp: the highest
  // cell with γ_w ≥ ½), with the air at rest above it up to the open top (p = 0 there):
  //   p_hydrostatic = ρ_w |g| (z_s − z) + ρ_air |g| (z_top − z_s), in the cells with water whose
  // centre lies below z_s (0 elsewhere).
  const int vertical = grid_.verticalAxis();
  const double gravity = std::abs(config_.physics.gravity[static_cast<std::size_t>(vertical)]);
  const double rho_water = composition_.water_density;
  const double rho_air = config_.materials.at(config_.physics.light_material).density;
  const double z_top = grid_.faceCoordinate(vertical, grid_.cells(vertical));
  std::vector<double> surface(static_cast<std::size_t>(grid_.cells(0)),
                              std::numeric_limits<double>::quiet_NaN());
  for (const auto& [x, z] : freeSurface(water_fields_)) {
    const long column = std::lround((x - grid_.origin(0)) / grid_.spacing(0) - 0.5);
    surface[static_cast<std::size_t>(column)] = z;
  }
  auto p_w = water_fields_.get("pressure").readOwned();
  auto s = water_fields_.get("gamma").readOwned();
  auto excess = out.writeOwned();
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const double z_s = surface[static_cast<std::size_t>(i)];
    const double z = grid_.cellCentre(vertical, vertical == 1 ? j : k);
    excess(i, j, k) = 0.0;  // no water here, no surface in the column, or above it
    if (s(i, j, k) <= 0.0 || std::isnan(z_s) || z > z_s) return;
    excess(i, j, k) =
        p_w(i, j, k) - rho_water * gravity * (z_s - z) - rho_air * gravity * (z_top - z_s);
  });
}

bool CoupledMixtureSolver::writeProfile(double time, const std::filesystem::path& run_folder) {
  // The water's free and phreatic surfaces; the driver still writes the mixture's profile.
  writeSurfaceProfiles(water_fields_, water_config_, run_folder, time, time);
  return false;
}

}  // namespace granflow
