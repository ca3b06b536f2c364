#include "granflow/solvers/kinematic_vof.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granflow {

KinematicVofSolver::KinematicVofSolver(const CaseConfig& config, FieldSet& fields)
    : config_(config),
      fields_(fields),
      grid_(fields.grid()),
      phases_(phasePairOf(config)),
      transport_(grid_, config.solver.advection_scheme == AdvectionScheme::Plic
                            ? VofFluxScheme::Plic
                            : VofFluxScheme::Upwind) {
  fields_.add("gamma", Location::cell());
  fields_.add("density", Location::cell());
  fields_.add("viscosity", Location::cell());
  for (int a = 0; a < grid_.dimension(); ++a)
    fields_.add(velocityFieldName(a, grid_.dimension()), Location::faceNormalTo(a));
}

void KinematicVofSolver::attach(StagePipeline& pipeline) {
  pipeline.add("properties", "prescribed_velocity",
               [this](const StepContext& c) { setVelocity(c.time + 0.5 * c.dt); });
  pipeline.add("interface_advection", "vof_" + toString(config_.solver.advection_scheme),
               [this](const StepContext& c) { advect(c); });
  pipeline.add("post_step", "phase_properties", [this](const StepContext&) { updateProperties(); });
}

void KinematicVofSolver::prepare(double time) {
  // The Courant rate is taken where the prescribed speed peaks (the vortex at t = 0), so Δt is
  // the same constant whatever the start time, and a restart takes the same steps.
  setVelocity(config_.solver.velocity.kind == PrescribedVelocityConfig::Kind::SingleVortex ? 0.0
                                                                                           : time);
  courant_rate_ = courantRate(fields_);
  setVelocity(time);
  updateProperties();
}

double KinematicVofSolver::stableDt(double cfl) const {
  return courant_rate_ > 0.0 ? cfl / courant_rate_ : config_.time.max_dt;
}

double KinematicVofSolver::streamFunction(double x, double z, double time) const {
  const PrescribedVelocityConfig& v = config_.solver.velocity;
  const int vertical = grid_.verticalAxis();
  if (v.kind == PrescribedVelocityConfig::Kind::Rotation) {
    const double dx = x - v.centre[0], dz = z - v.centre[vertical];
    return -0.5 * v.angular_velocity * (dx * dx + dz * dz);
  }
  const double pi = std::numbers::pi;
  const double sx = std::sin(pi * x), sz = std::sin(pi * z);
  return sx * sx * sz * sz * std::cos(pi * time / v.period) / pi;
}

double KinematicVofSolver::velocity(int axis, int i, int j, int k, double time) const {
  const PrescribedVelocityConfig& v = config_.solver.velocity;
  if (v.kind == PrescribedVelocityConfig::Kind::Uniform) return v.velocity[axis];
  const int vertical = grid_.verticalAxis();
  if (axis != 0 && axis != vertical) return 0.0;  // y in 3-D
  const std::array<int, 3> index{i, j, k};
  const int across = axis == 0 ? vertical : 0;
  // Corner coordinates of the face: its own position along `axis`, both ends across it.
  const double along = grid_.faceCoordinate(axis, index[axis]);
  const double c0 = grid_.faceCoordinate(across, index[across]);
  const double c1 = grid_.faceCoordinate(across, index[across] + 1);
  const double h = grid_.spacing(across);
  if (axis == 0)  // u_x = dψ/dz
    return (streamFunction(along, c1, time) - streamFunction(along, c0, time)) / h;
  return -(streamFunction(c1, along, time) - streamFunction(c0, along, time)) / h;  // -dψ/dx
}

void KinematicVofSolver::setVelocity(double time) {
  const int dim = grid_.dimension();
  for (int a = 0; a < dim; ++a) {
    Field& u = fields_.get(velocityFieldName(a, dim));
    {
      auto owned = u.writeOwned();
      forEach(u.owned(), [&](int i, int j, int k) { owned(i, j, k) = velocity(a, i, j, k, time); });
    }
    auto ghosted = u.writeGhosted();
    forEach(u.ghosted(),
            [&](int i, int j, int k) { ghosted(i, j, k) = velocity(a, i, j, k, time); });
  }
}

void KinematicVofSolver::advect(const StepContext& context) {
  last_stats_ = transport_.advect(fields_, context.dt, context.step);
}

void KinematicVofSolver::updateProperties() {
  updatePhaseProperties(fields_.get("gamma"), phases_, fields_.get("density"),
                        fields_.get("viscosity"));
}

// The monitors this solver offers, each a function of its state (clipped_cells is collective).
std::span<const KinematicVofSolver::MonitorEntry> KinematicVofSolver::monitorTable() {
  static constexpr MonitorEntry kMonitors[] = {
      // no linear solves in a kinematic run
      {"linear_iterations", [](const KinematicVofSolver&) { return 0.0; }},
      {"clipped_cells",
       [](const KinematicVofSolver& s) {
         return static_cast<double>(
             s.grid_.sum(static_cast<long long>(s.last_stats_.clipped_cells)));
       }},
  };
  return kMonitors;
}

std::vector<std::string> KinematicVofSolver::monitorNames() {
  std::vector<std::string> names;
  for (const MonitorEntry& entry : monitorTable()) names.emplace_back(entry.name);
  return names;
}

std::optional<double> KinematicVofSolver::monitor(const std::string& name) const {
  for (const MonitorEntry& entry : monitorTable())
    if (entry.name == name) return entry.value(*this);
  return std::nullopt;
}

}  // namespace granflow
