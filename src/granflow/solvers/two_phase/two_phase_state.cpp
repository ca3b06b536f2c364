#include "granflow/solvers/two_phase/two_phase_state.hpp"

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/numerics/porous_drag.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/solvers/porous_medium.hpp"

namespace granflow {

TwoPhaseState::TwoPhaseState(const CaseConfig& config_in, FieldSet& fields_in)
    : config(config_in), fields(fields_in), grid(fields_in.grid()), phases(phasePairOf(config_in)) {
  const int dim = grid.dimension();
  for (int s = 0; s < 6; ++s)
    boundaries.sides[static_cast<std::size_t>(s)] =
        config.boundaries[static_cast<std::size_t>(s)].kind;
  strain_rate_boundaries = boundaries;
  for (int a = 0; a < dim; ++a)
    gravity[static_cast<std::size_t>(a)] = config.physics.gravity[static_cast<std::size_t>(a)];
  for (int a = 0; a < dim; ++a) {
    const Location face = Location::faceNormalTo(a);
    const auto slot = static_cast<std::size_t>(a);
    face_density[slot] = std::make_unique<Field>(grid, face, "face_density");
    beta[slot] = std::make_unique<Field>(grid, face, "beta");
    scratch[slot] = std::make_unique<Field>(grid, face, "advection");
    old_face_density[slot] = std::make_unique<Field>(grid, face, "old_face_density");
    blocked[slot] = std::make_unique<Field>(grid, face, "blocked");
  }
  // The atmosphere beyond open sides: the light phase at rest, p = 0 at the top of the domain.
  atmosphere.reference[static_cast<std::size_t>(grid.verticalAxis())] =
      grid.faceCoordinate(grid.verticalAxis(), grid.cells(grid.verticalAxis()));
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    if (a != grid.verticalAxis()) atmosphere.reference[slot] = grid.origin(a);
    if (!grid.periodic(a)) atmosphere.weight[slot] = phases.rho_light * gravity[slot];
  }
  if (phases.heavy_rheology) {
    air_pore_pressure = std::make_unique<Field>(grid, Location::cell(), "air_pore_pressure");
    const auto air_at = [&](int i, int j, int k) {
      const auto centre = [&](int axis, int index) {
        return axis < dim ? grid.cellCentre(axis, index) : 0.0;
      };
      return atmosphere.at({centre(0, i), centre(1, j), centre(2, k)});
    };
    {
      auto owned = air_pore_pressure->writeOwned();
      forEach(air_pore_pressure->owned(),
              [&](int i, int j, int k) { owned(i, j, k) = air_at(i, j, k); });
    }
    // The same formula beyond the domain's sides (no extrapolation needed: it is linear).
    auto ghosted = air_pore_pressure->writeGhosted();
    forEach(air_pore_pressure->ghosted(),
            [&](int i, int j, int k) { ghosted(i, j, k) = air_at(i, j, k); });
    pore_pressure = air_pore_pressure.get();
  }
}

TwoPhaseState::~TwoPhaseState() = default;

std::array<Field*, 3> TwoPhaseState::velocities() {
  std::array<Field*, 3> u{nullptr, nullptr, nullptr};
  for (int a = 0; a < grid.dimension(); ++a) u[static_cast<std::size_t>(a)] = &velocity(a);
  return u;
}

std::array<const Field*, 3> TwoPhaseState::faceFields(const FaceFields& set) const {
  std::array<const Field*, 3> out{nullptr, nullptr, nullptr};
  for (int a = 0; a < grid.dimension(); ++a)
    out[static_cast<std::size_t>(a)] = set[static_cast<std::size_t>(a)].get();
  return out;
}

std::array<Field*, 3> TwoPhaseState::writableFaceFields(FaceFields& set) {
  std::array<Field*, 3> out{nullptr, nullptr, nullptr};
  for (int a = 0; a < grid.dimension(); ++a)
    out[static_cast<std::size_t>(a)] = set[static_cast<std::size_t>(a)].get();
  return out;
}

void TwoPhaseState::refreshVelocityGhosts() {
  for (int a = 0; a < grid.dimension(); ++a) {
    Field& u = velocity(a);
    u.updateGhosts();
    fillVelocityGhosts(u, a, boundaries);
  }
}

void TwoPhaseState::enforceWallNormalVelocity(int axis) {
  granflow::enforceWallNormalVelocity(velocity(axis), axis, boundaries);
}

void TwoPhaseState::computeFaceDensities(FaceFields& target) {
  const int dim = grid.dimension();
  Field& gamma = fields.get("gamma");
  gamma.updateGhosts();
  extrapolateBoundaryGhosts(gamma);
  auto g = gamma.readGhosted();
  for (int a = 0; a < dim; ++a) {
    Field& rho_f = *target[static_cast<std::size_t>(a)];
    auto rho = rho_f.writeOwned();
    // γ at the faces, the mean of the two cells (a boundary face takes its inside cell, which
    // its mirrored ghost would give anyway), then ρ(γ) in place.
    cellToFaceMean(a, grid.cells(a), grid.periodic(a), rho_f.owned(), g.view(), rho.view());
    double* values = rho.view().data();
    const std::size_t count = rho_f.owned().count();
    for (std::size_t p = 0; p < count; ++p)
      values[p] = mixtureDensity(values[p], phases.rho_heavy, phases.rho_light);
  }
}

void TwoPhaseState::applyBlockedFaces() {
  for (int a = 0; a < grid.dimension(); ++a) {
    auto u = velocity(a).writeOwned();
    auto b = blocked[static_cast<std::size_t>(a)]->readOwned();
    forEach(velocity(a).owned(), [&](int i, int j, int k) { u(i, j, k) *= 1.0 - b(i, j, k); });
  }
}

void TwoPhaseState::addGravity(double dt) {
  for (int a = 0; a < grid.dimension(); ++a) {
    const double g = gravity[static_cast<std::size_t>(a)];
    if (g == 0.0) continue;
    auto u = velocity(a).writeOwned();
    forEach(velocity(a).owned(), [&](int i, int j, int k) { u(i, j, k) += dt * g; });
    enforceWallNormalVelocity(a);
  }
}

void TwoPhaseState::updateProjectionCoefficients(double dt) {
  for (int a = 0; a < grid.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    auto b = beta[slot]->writeOwned();
    auto rho = face_density[slot]->readOwned();
    auto cover = blocked[slot]->readOwned();
    forEach(beta[slot]->owned(),
            [&](int i, int j, int k) { b(i, j, k) = (1.0 - cover(i, j, k)) * dt / rho(i, j, k); });
  }
}

}  // namespace granflow
