#pragma once
// Kinematic VOF solver (solver type "advection"): the heavy-phase fraction γ carried by a
// prescribed, discretely divergence-free velocity field, with no dynamics. It exercises the
// interface-capturing numerics on the classic tests (Zalesak's slotted disk in solid rotation,
// the time-reversed single vortex) and serves as the platform's default case.
//
//   ∂γ/∂t + ∇·(γ u) = 0,  ∇·u = 0      (eqs 4.7, 4.1 of the dissertation, u given)
//
// Velocities come from a stream function ψ sampled at cell corners, u_x = ∂ψ/∂z, u_z = −∂ψ/∂x
// differenced across each face, so the discrete divergence of every cell is zero to round-off:
//   uniform        u = U (any dimension)
//   rotation       ψ = −ω/2 ((x − x_c)² + (z − z_c)²)                 counter-clockwise
//   single_vortex  ψ = (1/π) sin²(πx) sin²(πz) cos(πt/T)   (Rider & Kothe 1998; unit square)
// In 3-D rotation and vortex act in the x-z plane (u_y = 0). Velocities are evaluated at the
// middle of each step. Ghost cells outside the domain take the nearest interior γ.
// Density and viscosity follow γ through the two materials (physics/phase_properties.hpp).

#include <span>
#include <string_view>
#include <vector>

#include "granflow/solvers/phase_transport.hpp"
#include "granflow/solvers/solver.hpp"

namespace granflow {

class KinematicVofSolver : public Solver {
 public:
  KinematicVofSolver(const CaseConfig& config, FieldSet& fields);

  std::string type() const override { return "advection"; }
  void attach(StagePipeline& pipeline) override;
  void prepare(double time) override;
  double stableDt(double cfl) const override;
  std::vector<std::string> stateFields() const override { return {"gamma"}; }
  std::vector<std::string> outputFields() const override { return outputFieldsFor(config_); }
  static std::vector<std::string> outputFieldsFor(const CaseConfig&) {
    return {"gamma", "velocity", "density", "viscosity"};
  }
  std::optional<double> monitor(const std::string& name) const override;
  // The names monitor() answers, in the order of its table.
  static std::vector<std::string> monitorNames();

  // Sets the face velocities to the prescribed field at time t (owned and ghost faces).
  void setVelocity(double time);
  // One step of interface advection over dt (velocity as set).
  void advect(const StepContext& context);
  void updateProperties();

 private:
  struct MonitorEntry {
    std::string_view name;
    double (*value)(const KinematicVofSolver&);
  };
  static std::span<const MonitorEntry> monitorTable();

  double streamFunction(double x, double z, double time) const;
  double velocity(int axis, int i, int j, int k, double time) const;

  const CaseConfig& config_;
  FieldSet& fields_;
  const Grid& grid_;
  PhasePair phases_;
  VolumeFractionTransport transport_;
  double courant_rate_ = 0.0;  // max over cells of sum_d |u_d| / h_d, per second
  VofSweepStats last_stats_;
};

}  // namespace granflow
