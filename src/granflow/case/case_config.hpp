#pragma once
// The in-memory form of a case file (docs/case-format.md is the user-facing schema).
// Everything is in SI units. In 2-D the axes are x (horizontal) and z (vertical, index 1);
// in 3-D they are x, y (horizontal) and z (vertical, index 2). Arrays are sized by `dimension`.
//
// A CaseConfig is produced only by loadCase()/parseCase() (case_parser.hpp), which validate it
// completely: code that receives one may assume every value is present, typed and in range.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "granflow/case/richards_config.hpp"
#include "granflow/case/settings.hpp"
#include "granflow/core/boundary_kind.hpp"
#include "granflow/core/geometry.hpp"
#include "granflow/physics/dilatancy.hpp"
#include "granflow/physics/gate_motion.hpp"
#include "granflow/physics/rheology.hpp"

namespace granflow {

struct GridConfig {
  int dimension = 2;                  // 2 (x-z) or 3 (x-y-z)
  Vec3 origin{0.0, 0.0, 0.0};         // lower corner; unused components are 0
  Vec3 extent{1.0, 1.0, 1.0};         // lengths, > 0
  std::array<int, 3> cells{1, 1, 1};  // cell counts, >= 1 (unused components are 1)
};

struct TimeConfig {
  double end = 1.0;                  // simulated end time, s (> 0)
  double cfl = 0.5;                  // advective Courant number (0, 1]
  double max_dt = 1.0;               // s (> 0)
  std::optional<double> initial_dt;  // s; default: max_dt limited by the CFL of the initial state
  // Δt ≤ C_g sqrt(h / |g|), the bound of the grid's shortest free-surface gravity wave; C_g in
  // (0, 2] (the explicit interface is unstable near 2.2); unset: C_g = cfl.
  std::optional<double> gravity_wave_cfl;
};

// A material of the heavy or light phase, as the parser built it.
struct MaterialConfig {
  std::string name;
  // The model's name in the case file (kRheologyModels, physics/rheology.hpp), for messages
  // only: code asks `rheology` what the material is.
  std::string model_name = "newtonian";
  double density = 0.0;    // kg/m^3 (> 0)
  double viscosity = 0.0;  // Pa s (>= 0), a newtonian material's
  // A non-Newtonian model with its parameters, checked by the parser (physics/rheology.hpp);
  // unset: newtonian with `viscosity`.
  std::optional<RheologyModel> rheology;
  // Its regularisation (strain_rate_floor, viscosity_min, viscosity_max; defaults where unset).
  Regularisation regularisation;

  bool newtonian() const { return !rheology; }
  // A saturated-mixture model (eq 6.7): needs the pore pressure of the coupled solver.
  bool saturatedMixture() const {
    return rheology && std::holds_alternative<SaturatedMixture>(*rheology);
  }
};

// One side of the box (core/boundary_kind.hpp).
struct BoundaryConfig {
  BoundaryKind kind = BoundaryKind::NoSlipWall;
  // Coulomb slip (physics/bed_friction.hpp): a no-slip wall that lets the heavy phase slide once
  // the wall shear stress reaches friction_coefficient × normal stress. Two-phase solver only.
  std::optional<double> friction_coefficient;
};

struct OutputConfig {
  std::vector<std::string> fields{"gamma"};     // fields written to VTK
  double field_interval = 0.0;                  // s; 0: only the initial and final state
  std::vector<std::string> monitors{"volume"};  // CSV columns beyond time, dt, step
  double monitor_interval = 0.0;                // s; 0: every step
  std::vector<double> profile_times;            // s, ascending
  double checkpoint_interval = 0.0;             // s; 0: only at the end (and on signals/divergence)
  int checkpoint_keep = 3;                      // newest interval checkpoints kept (>= 1)
};

// Prescribed velocity for the kinematic (advection-only) solver.
struct PrescribedVelocityConfig {
  enum class Kind { Uniform, Rotation, SingleVortex };
  Kind kind = Kind::Uniform;
  Vec3 velocity{0, 0, 0};         // Uniform: m/s
  Vec3 centre{0, 0, 0};           // Rotation: centre of solid-body rotation
  double angular_velocity = 0.0;  // Rotation: rad/s, counter-clockwise in the x-z plane
  double period = 0.0;            // SingleVortex: time-reversal period T, s (> 0)
};

struct SolverConfig {
  SolverType type = SolverType::Advection;  // advection (kinematic VOF test) | two_phase | ...
  AdvectionScheme advection_scheme = AdvectionScheme::Upwind;  // upwind | plic
  PrescribedVelocityConfig velocity;                           // only for type == advection
  // two_phase: "consistent" carries the face density with the momentum fluxes (large density
  // ratios); "velocity" advects u alone.
  MomentumAdvection momentum_advection = MomentumAdvection::Consistent;
  // two_phase, granular heavy phase: the shear stress on no-slip walls from the state at the wall
  // ("wall": the grains' normal stress on it, Coulomb's μ σ_n; physics/wall_stress.hpp) or from
  // the two cells beside each wall face, as inside the domain ("cells").
  GranularWallStress granular_wall_stress = GranularWallStress::Wall;
  // two_phase: "standard" adds gravity after the viscous step and solves for pⁿ⁺¹; "incremental"
  // puts Δt (g − ∇pⁿ/ρ) into the predictor and solves for the increment, so a deposit below its
  // yield stress (or held by a Coulomb bed) is held exactly, at the price of the explicit
  // transposed viscous stress, which that predictor cannot feed; "projected" adds g Δt and
  // projects before the viscous step (solenoidal, transposed stress kept), then solves for the
  // increment (solvers/two_phase/splitting_step.hpp). The parser's default is projected for a
  // non-Newtonian heavy phase without porous media, standard otherwise.
  PressureSplitting pressure_splitting = PressureSplitting::Standard;
  // Relative tolerance of the pressure CG, ||b - A p||_2 <= tol ||b||_2 (pressure_poisson.hpp).
  // The divergence left behind is the residual, so the phase volumes drift by about tol per
  // solve: long quasi-static runs (tens of thousands of steps) need a tighter one.
  double pressure_tolerance = 1e-10;
};

struct PhysicsConfig {
  Vec3 gravity{0.0, -9.81, 0.0};  // m/s^2, by grid axis; default -9.81 along the vertical axis
  std::string heavy_material;     // material of gamma = 1 (default: first region's material)
  std::string light_material;     // material of gamma = 0 (default: "air" if defined)
};

// The gate that holds the reservoir (on the low-x side) and releases it (§4.6): a thin wall in
// the plane x = position (snapped to the nearest cell face) from its lower edge (the lip, at
// z_min + gateLipHeight(motion, t)) up to the top of the domain. Two-phase solver only.
struct GateConfig {
  double position = 0.0;  // x of the gate, m (inside the domain)
  GateMotion motion;      // lift law (eq 4.21)
  int line = 0;           // line in the case file
};

// A porous medium (solver two_phase; docs/case-format.md, "porous"): where it is, its porosity n
// and ONE of intrinsic permeability k (m²), hydraulic conductivity K (m/s, converted with the
// heavy material: k = K μ / (ρ g)) or grain diameter D50 (m, Ergun: physics/darcy_forchheimer).
struct PorousRegionConfig {
  RegionConfig shape;  // box, polygon, disk or height; shape.material is unused
  double porosity = 1.0;
  enum class Permeability { Intrinsic, Conductivity, GrainDiameter };
  Permeability given = Permeability::Intrinsic;
  double value = 0.0;  // k, K or D50 as `given` says
};
// A reservoir held at a level (the steady drainage, §5.6): after every step γ in the box is reset
// to 1 below `level` and 0 above (cut cells by their fill); the volume added is monitored.
struct HeldLevelConfig {
  Vec3 min{0, 0, 0}, max{0, 0, 0};
  double level = 0.0;  // m, vertical coordinate
};
struct PorousConfig {
  std::vector<PorousRegionConfig> regions;  // later regions win; none: no medium, no drag
  std::optional<HeldLevelConfig> held_level;
  // The medium's fields are set by another solver between steps (the coupled mixture solver:
  // the grains are the medium); no regions. Never set by a case file.
  bool external = false;
};

// The coupled mixture solver (solver type coupled_mixture; docs/case-format.md, "mixture"): the
// heavy phase is the grain-water mixture; the pore water is a second two-phase flow (water and
// the light phase) through the grains (solvers/coupled_mixture.hpp).
// mixture.dilatancy: a packing that dilates and contracts (physics/dilatancy.hpp, issue 23).
struct DilatancyConfig {
  DilatancyLaw law;  // K, φ_c, b and the regime of φ_eq
  // The pore water's drag: Carman-Kozeny k(φ) with n = 1 − φ, or the rest/moving values (§6.3).
  enum class Permeability { CarmanKozeny, Fixed } permeability = Permeability::CarmanKozeny;
  double grain_diameter = 0.0;  // d, m: Carman-Kozeny and the inertial number (0: not needed)
};

struct MixtureConfig {
  double solid_fraction = 0.0;  // φs of the mixture, (0, 1)
  double grain_density = 0.0;   // ρs, kg/m³
  std::string water_material;   // a newtonian material: the pore water
  std::vector<RegionConfig>
      water_regions;  // initial water (pores filled, clear water); may be empty
  // Pores at rest and where the mixture moves faster than speed_threshold (§6.3).
  double porosity_rest = 0.0, permeability_rest = 0.0;      // −, m²
  double porosity_moving = 0.0, permeability_moving = 0.0;  // −, m²
  double speed_threshold = 0.0;                             // m/s
  // The water's boundary per side: the mixture's, except where set here (a Coulomb-slip side of
  // the mixture is free-slip for the water unless set: "slip for the water", §6.3).
  std::array<std::optional<BoundaryConfig>, 6> water_boundaries;
  // Verification: the grains stay where they are (no mixture step, u_s = 0): the water then
  // drains through a static medium, as the porous Navier-Stokes solver.
  bool hold_grains = false;
  // Absent: the packing is fixed at solid_fraction (the model of chapter 6, unchanged).
  std::optional<DilatancyConfig> dilatancy;
};

struct CaseConfig {
  std::string source_path;  // file it was read from ("<string>" for in-memory text)
  std::string name;         // run folder name: [A-Za-z0-9_.-]+
  std::string description;
  GridConfig grid;
  TimeConfig time;
  PhysicsConfig physics;
  std::map<std::string, MaterialConfig> materials;
  std::vector<RegionConfig> regions;
  // Indexed by side: 0 x_min, 1 x_max, 2 y_min, 3 y_max, 4 z_min, 5 z_max (in 2-D the vertical
  // sides are still 4 and 5; 2 and 3 are unused).
  std::array<BoundaryConfig, 6> boundaries;
  OutputConfig output;
  SolverConfig solver;
  std::optional<GateConfig> gate;
  PorousConfig porous;
  // PETSc options per solver prefix, e.g. {"ns", "-ksp_type cg -pc_type hypre"}: each option is
  // applied as -ns_ksp_type cg ... unless the command line already sets it.
  std::map<std::string, std::string> solver_options;
  RichardsConfig richards;  // solver type richards only (richards_config.hpp)
  MixtureConfig mixture;    // solver type coupled_mixture only

  // The 1-based line of every key path the parser read, e.g. "grid.cells", "solver_options.ns",
  // "initial.regions[1]", "materials.grains.mu_s", so that checks made after parsing (by the
  // solvers) can point at the file.
  std::map<std::string, int> key_lines;
  // The line of `key_path` or, if the file does not have it, of its nearest parent that it has
  // (an output section without fields: "output.fields" gives the line of "output"); 1 when
  // nothing is known but the case came from a file or text, 0 for a case built in code.
  int lineOf(const std::string& key_path) const;
};

}  // namespace granflow
