#include "granflow/solvers/two_phase/modules/coulomb_slip_walls.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/physics/bed_friction.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/solvers/two_phase/modules/wall_faces.hpp"

namespace granflow {

bool CoulombSlipWalls::wanted(const CaseConfig& config) {
  for (const BoundaryConfig& boundary : config.boundaries)
    if (boundary.friction_coefficient) return true;
  return false;
}

CoulombSlipWalls::CoulombSlipWalls(TwoPhaseState& state, ViscousStep& viscous,
                                   const SplittingStep& splitting)
    : state_(state), splitting_(splitting) {
  const int dim = state.grid.dimension();
  for (int side = 0; side < 6; ++side) {
    const auto s = static_cast<std::size_t>(side);
    if (!state.config.boundaries[s].friction_coefficient) continue;
    const int normal = wallAxis(side, dim);
    std::array<const Field*, 3> caps{nullptr, nullptr, nullptr};
    for (int a = 0; a < dim; ++a) {
      if (a == normal) continue;
      auto& cap = caps_[s][static_cast<std::size_t>(a)];
      cap = std::make_unique<Field>(state.grid, Location::faceNormalTo(a), "wall_viscosity_cap");
      caps[static_cast<std::size_t>(a)] = cap.get();
    }
    viscous.operatorSolver().setWallViscosityCap(side, caps);
    state.strain_rate_boundaries.sides[s] = BoundaryKind::FreeSlipWall;
    state.strain_rate_sees_other_walls = true;
  }
  state.implicit_viscosity_required = true;
}

void CoulombSlipWalls::attach(StagePipeline& pipeline) {
  pipeline.add(
      "momentum", "coulomb_slip_walls", [this](const StepContext& c) { updateCaps(c.dt); },
      two_phase_slot::kWallCaps);
}

void CoulombSlipWalls::updateCaps(double dt) {
  const Grid& grid = state_.grid;
  const int dim = grid.dimension();
  Field& pressure = state_.fields.get("pressure");
  pressure.updateGhosts();
  extrapolateBoundaryGhosts(pressure);
  auto p = pressure.readGhosted();
  // Saturated grains rub on the bed with their effective normal stress p − χ p_w.
  std::optional<Field::Access<const double>> p_w;
  if (state_.pore_pressure) p_w.emplace(state_.pore_pressure->readGhosted());
  auto normalStress = [&](int i, int j, int k) {
    return p(i, j, k) - (p_w ? (*p_w)(i, j, k) : 0.0);
  };
  Field& viscosity = state_.fields.get("viscosity");
  viscosity.updateGhosts();
  auto eta = viscosity.readGhosted();
  for (int side = 0; side < 6; ++side) {
    const auto s = static_cast<std::size_t>(side);
    if (!state_.config.boundaries[s].friction_coefficient) continue;
    const double friction = *state_.config.boundaries[s].friction_coefficient;
    const int normal = wallAxis(side, dim);
    const auto sn = static_cast<std::size_t>(normal);
    const int row = side % 2 == 0 ? 0 : grid.cells(normal) - 1;  // the cells touching the wall
    const double distance = 0.5 * grid.spacing(normal);
    for (int a = 0; a < dim; ++a) {
      const auto sa = static_cast<std::size_t>(a);
      Field* cap_field = caps_[s][sa].get();
      if (!cap_field) continue;
      auto cap = cap_field->writeOwned();
      auto u = state_.velocity(a).readOwned();
      forEachWallFace(
          grid, *cap_field, normal, row, a,
          [&](int i, int j, int k, const std::array<int, 3>& left,
              const std::array<int, 3>& right) {
            // σ_n: the pressure on the wall, extrapolated linearly from the first two cell rows
            // (second order; the wall-cell value is half a cell too shallow), averaged over the two
            // cells the face lies between.
            const int inward = side % 2 == 0 ? 1 : -1;
            auto extrapolatedStress = [&](std::array<int, 3> cell) {
              const double first = normalStress(cell[0], cell[1], cell[2]);
              if (grid.cells(normal) < 2) return first;
              cell[sn] += inward;
              return 1.5 * first - 0.5 * normalStress(cell[0], cell[1], cell[2]);
            };
            const double sigma = 0.5 * (extrapolatedStress(left) + extrapolatedStress(right));
            const double floor = state_.phases.regularisation.strain_rate_floor;
            const double g_a = state_.gravity[sa];
            if (!splitting_.gravityBeforeViscous()) {
              // Gravity is added after the viscous step, so a block that the wall holds ends every
              // step with uⁿ = g_a Δt exactly: that kick is not slip (the wall must see 0 and stay
              // no-slip). A sliding block (uⁿ well away from the kick) uses uⁿ itself.
              const double kick = dt * g_a;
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
            const double slip = std::abs(u(i, j, k)) + 0.5 * std::abs(g_a) * dt;
            cap(i, j, k) = coulombWallViscosityCap(friction, sigma, slip, distance, floor);
          });
    }
  }
}

}  // namespace granflow
