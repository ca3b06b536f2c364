#include "granflow/solvers/two_phase/modules/gate.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/physics/gate_motion.hpp"
#include "granflow/physics/phase_properties.hpp"

namespace granflow {

GateModule::GateModule(TwoPhaseState& state) : state_(state), gate_(*state.config.gate) {
  face_ = static_cast<int>(
      std::lround((gate_.position - state.grid.origin(0)) / state.grid.spacing(0)));
}

void GateModule::attach(StagePipeline& pipeline) {
  pipeline.add(
      "properties", "gate", [this](const StepContext& c) { update(c.time + c.dt); },
      two_phase_slot::kInternalWalls);
  pipeline.add(
      "momentum", "gate_drag", [this](const StepContext& c) { applyDrag(c.dt); },
      two_phase_slot::kWallDrag);
}

double GateModule::stableDt(double cfl) const {
  const Grid& grid = state_.grid;
  const int vertical = grid.dimension() - 1;
  if (gate_.motion.kind != GateMotion::Instantaneous &&
      lip_ < grid.cells(vertical) * grid.spacing(vertical) && gate_.motion.v0 > 0.0)
    return cfl * grid.spacing(vertical) / gate_.motion.v0;
  return TwoPhaseModule::stableDt(cfl);
}

std::map<std::string, std::function<double()>> GateModule::monitors() const {
  const Grid& grid = state_.grid;
  return {{"gate_lip", [this, &grid] {
             const int vertical = grid.dimension() - 1;
             return std::min(lip_, grid.cells(vertical) * grid.spacing(vertical));  // once clear
           }}};
}

void GateModule::update(double time) {
  const Grid& grid = state_.grid;
  const int vertical = grid.dimension() - 1;
  const double h = grid.spacing(vertical), bed = grid.origin(vertical);
  lip_ = gateLipHeight(gate_.motion, time);
  lip_velocity_ = gateLipVelocity(gate_.motion, time);
  Field& cover = *state_.blocked[0];
  auto b = cover.writeOwned();
  forEach(cover.owned(), [&](int i, int j, int k) {
    const int row = vertical == 1 ? j : k;
    const double face_low = bed + row * h;
    b(i, j, k) = i == face_ ? coveredFraction(bed + lip_, face_low, face_low + h) : 0.0;
  });
}

void GateModule::applyDrag(double dt) {
  const Grid& grid = state_.grid;
  const PhasePair& phases = state_.phases;
  const int dim = grid.dimension(), vertical = dim - 1;
  const double hx = grid.spacing(0), hz = grid.spacing(vertical), bed = grid.origin(vertical);
  const int column = face_ - 1;  // the cells touching the gate's upstream face
  Field& gamma = state_.fields.get("gamma");
  Field& pressure = state_.fields.get("pressure");
  for (Field* f : {&gamma, &pressure}) {
    f->updateGhosts();
    extrapolateBoundaryGhosts(*f);
  }
  auto g = gamma.readGhosted();
  auto p = pressure.readGhosted();
  std::optional<Field::Access<const double>> p_w;
  if (state_.pore_pressure) p_w.emplace(state_.pore_pressure->readGhosted());
  auto rho = state_.face_density[static_cast<std::size_t>(vertical)]->readOwned();
  Field& w_field = state_.velocity(vertical);
  auto w = w_field.writeOwned();
  const int top = grid.cells(vertical);
  // No viscosity floor here: η_min keeps the free surface from acting as water, but at the
  // gate's shear rate it would be a drag well above the yield stress and fling the surface
  // grains up with the gate.
  Regularisation unfloored = phases.regularisation;
  unfloored.viscosity_min = 0.0;
  forEach(w_field.owned(), [&](int i, int j, int k) {
    const int row = vertical == 1 ? j : k;
    if (i != column || row == 0 || row == top) return;  // wall faces stay as they are
    const double z = bed + row * hz;
    const double cover = coveredFraction(bed + lip_, z - 0.5 * hz, z + 0.5 * hz);
    if (cover <= 0.0) return;
    auto face_mean = [&](const auto& view) {
      return vertical == 1 ? 0.5 * (view(i, j - 1, k) + view(i, j, k))
                           : 0.5 * (view(i, j, k - 1) + view(i, j, k));
    };
    // The wall's viscosity at the wall's own shear rate |v_gate − w|/(h/2): a frictional heavy
    // phase then carries at most its yield stress μ p along the gate (it slides against the
    // gate rather than being lifted as a block), a Newtonian one its η.
    const double wall_shear = std::abs(lip_velocity_ - w(i, j, k)) / (0.5 * hx);
    double eta_heavy = phases.eta_heavy;
    if (phases.heavy_rheology)
      eta_heavy = effectiveViscosity(
                      *phases.heavy_rheology,
                      {wall_shear, face_mean(p), p_w ? face_mean(p_w->view()) : 0.0, face_mean(g)},
                      unfloored)
                      .eta;
    const double eta_face = mixtureViscosity(face_mean(g), eta_heavy, phases.eta_light);
    const double coupling = cover * dt * 2.0 * eta_face / (rho(i, j, k) * hx * hx);
    w(i, j, k) = (w(i, j, k) + coupling * lip_velocity_) / (1.0 + coupling);
  });
}

}  // namespace granflow
