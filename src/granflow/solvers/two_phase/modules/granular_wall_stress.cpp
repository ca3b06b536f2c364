#include "granflow/solvers/two_phase/modules/granular_wall_stress.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/physics/wall_stress.hpp"
#include "granflow/solvers/two_phase/modules/wall_faces.hpp"

namespace granflow {

bool GranularWallStressModule::actsOn(const TwoPhaseState& state, int side) {
  const auto s = static_cast<std::size_t>(side);
  return state.boundaries.sides[s] == BoundaryKind::NoSlipWall &&
         !state.config.boundaries[s].friction_coefficient;
}

bool GranularWallStressModule::wanted(const TwoPhaseState& state) {
  if (!state.phases.heavy_rheology ||
      state.config.solver.granular_wall_stress != GranularWallStress::Wall)
    return false;
  const int dim = state.grid.dimension();
  for (int normal = 0; normal < dim; ++normal)
    for (bool high : {false, true})
      if (actsOn(state, sideOf(normal, high, dim))) return true;
  return false;
}

GranularWallStressModule::GranularWallStressModule(TwoPhaseState& state, ViscousStep& viscous)
    : state_(state) {
  const int dim = state.grid.dimension();
  for (int normal = 0; normal < dim; ++normal)
    for (bool high : {false, true}) {
      const int side = sideOf(normal, high, dim);
      if (!actsOn(state, side)) continue;
      const auto s = static_cast<std::size_t>(side);
      std::array<const Field*, 3> walls{nullptr, nullptr, nullptr};
      for (int a = 0; a < dim; ++a) {
        if (a == normal) continue;
        auto& wall = wall_viscosity_[s][static_cast<std::size_t>(a)];
        wall = std::make_unique<Field>(state.grid, Location::faceNormalTo(a), "wall_viscosity");
        walls[static_cast<std::size_t>(a)] = wall.get();
      }
      viscous.operatorSolver().setWallViscosity(side, walls);
    }
  state.implicit_viscosity_required = true;
}

void GranularWallStressModule::attach(StagePipeline& pipeline) {
  pipeline.add(
      "properties", "granular_wall_stress", [this](const StepContext&) { update(); },
      two_phase_slot::kWallViscosity);
}

void GranularWallStressModule::update() {
  const Grid& grid = state_.grid;
  const PhasePair& phases = state_.phases;
  const int dim = grid.dimension();
  Field& pressure = state_.fields.get("pressure");
  pressure.updateGhosts();
  extrapolateBoundaryGhosts(pressure);
  auto p = pressure.readGhosted();
  auto gamma = state_.fields.get("gamma").readGhosted();  // ghosts filled by phase_properties
  auto p_w = state_.pore_pressure->readGhosted();
  for (int normal = 0; normal < dim; ++normal)
    for (bool high : {false, true}) {
      const auto s = static_cast<std::size_t>(sideOf(normal, high, dim));
      const auto sn = static_cast<std::size_t>(normal);
      const int row = high ? grid.cells(normal) - 1 : 0;  // the cells touching the wall
      const int inward = high ? -1 : 1;
      const double h = grid.spacing(normal), gravity = state_.gravity[sn];
      // What one wall cell contributes: its pressure carried to the wall and the pore pressure
      // extrapolated linearly (exact for the air at rest).
      struct CellContact {
        double gamma, pressure, pore_pressure;
      };
      auto contactOf = [&](std::array<int, 3> cell) {
        CellContact c{};
        c.gamma = std::clamp(gamma(cell[0], cell[1], cell[2]), 0.0, 1.0);
        c.pressure = wallPressure(p(cell[0], cell[1], cell[2]),
                                  mixtureDensity(c.gamma, phases.rho_heavy, phases.rho_light),
                                  gravity, h, high);
        c.pore_pressure = p_w(cell[0], cell[1], cell[2]);
        if (grid.cells(normal) > 1) {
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
        auto u = state_.velocity(a).readOwned();
        forEachWallFace(
            grid, *wall_field, normal, row, a,
            [&](int i, int j, int k, const std::array<int, 3>& left,
                const std::array<int, 3>& right) {
              const CellContact l = contactOf(left), r = contactOf(right);
              WallContact contact;
              contact.coverage = 0.5 * (l.gamma + r.gamma);
              contact.pressure = 0.5 * (l.pressure + r.pressure);
              contact.pore_pressure = 0.5 * (l.pore_pressure + r.pore_pressure);
              contact.shear_rate = std::abs(u(i, j, k)) / (0.5 * h);  // no-slip sides are at rest
              wall(i, j, k) = wallViscosity(*phases.heavy_rheology, phases.regularisation, contact,
                                            phases.eta_light);
            });
      }
    }
}

}  // namespace granflow
