#pragma once
// Richards solver (solver type "richards"): variably saturated flow in a rigid porous medium,
// pressure head h (m) at cell centres, gravity along −z (the last axis). Dissertation §5.2:
//
//   pressure-head form   [C(h) + Ss S_w] ∂h/∂t = ∇·[K(h) ∇(h + z)]                       (5.7)
//   mixed form           ∂θ/∂t + Ss S_w ∂h/∂t  = ∇·[K(h) ∇(h + z)]                       (5.9)
//   switching            per cell, the pressure-head form while |h − h^n| < h0 in the step,
//                        the mixed form once it exceeds it (Hao et al. 2005, h0 = 0.03 m)
//
// Cell-centred finite volumes, backward Euler. The flux into a cell through a face is
// K_f A (H_nb − H_c) / d with H = h + z and K_f the arithmetic (default), harmonic or upstream
// mean of the two cells' K; a boundary face is half a cell away. One residual R(h) (water volume
// per second, per cell) is solved either by the modified Picard iteration of Celia, Bouloutas &
// Zarba (1990) — Jacobian with K lagged — or by Newton with the full Jacobian; both through
// PETSc SNES (newtonls with backtracking line search for both) and KSP, options
// prefix "richards_". Convergence: max |δh| < head_tolerance and max |R| Δt / V <
// residual_tolerance.
//
// Boundaries per side (case richards.boundaries), or per patch of a side (a box of its faces,
// by their centres): no flow, fixed h, fixed h + z, flux, the dynamic seepage face (§5.2.3,
// Scudeler et al. 2017) and the atmospheric surface; every value a constant or a time series
// (heads and levels at the end of the substep, fluxes as the series' mean over it). Seepage: a
// face below the outside water level is held at h = level − z; above it a face is an outflow
// face at h = 0 when its cell is saturated (h_c >= 0) and water leaves, no-flow otherwise.
// Atmospheric (physics/atmospheric_boundary.hpp): the potential flux, bounded by the face's flux
// at the ponding head and at the limiting suction. Both choices are made face by face at every
// residual evaluation, i.e. within every nonlinear iteration, so the converged state is
// consistent with them. Cells containing richards.fixed_points hold their head.
//
// A soil with an anisotropy_angle (2-D, physics/anisotropic_conductivity.hpp) adds to each
// face's flux the cross term K A_xz ∂H/∂t (t the face's tangential axis; the mean of the two
// cells' centred gradients, and of their K A_xz) and makes the matrix a 9-point one; without
// one the faces carry no such term and the scheme is the 5-point one of the axis-aligned tensor.
//
// Sources inside the domain (richards.sources, physics/groundwater_sources.hpp): a well adds its
// rate (the series' mean over the substep) shared equally among the cells of its region, a drain
// takes C/N (h − h_d)⁺ from each of its N cells, both in the residual (the drain's slope in the
// Jacobian, Newton and Picard alike: the law is linear above h_d). Fixed cells hold their head
// and take no source.
//
// Time: the driver's step is covered by substeps of an adaptive Δt that grows after steps that
// converge in few iterations and shrinks after many; a failed substep is rejected and retried at
// half the Δt; below numerics.min_dt the solver throws DivergenceError (the driver keeps the last
// good checkpoint). Mass balance uses the same face fluxes as the residual: the ratio of the
// change in stored water (true θ) to the net inflow, per step and cumulative, and the same water
// by term (each boundary's and each source's inflow and outflow, the fixed cells).

#include <petscsnes.h>
#include <filesystem>
#include <optional>

#include <array>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "granflow/physics/groundwater_sources.hpp"
#include "granflow/physics/soil_water_retention.hpp"
#include "granflow/solvers/solver.hpp"

namespace granflow {

class RichardsSolver : public Solver {
 public:
  RichardsSolver(const CaseConfig& config, FieldSet& fields);
  ~RichardsSolver() override;
  RichardsSolver(const RichardsSolver&) = delete;
  RichardsSolver& operator=(const RichardsSolver&) = delete;

  std::string type() const override { return "richards"; }
  void attach(StagePipeline& pipeline) override;
  void prepare(double time) override;
  double stableDt(double) const override { return dt_next_; }
  std::vector<std::string> stateFields() const override { return {"h", "h_previous"}; }
  std::map<std::string, double> checkpointScalars() const override;
  void restoreCheckpointScalars(const std::map<std::string, double>& scalars) override;
  std::vector<std::string> outputFields() const override { return outputFieldsFor(config_); }
  static std::vector<std::string> outputFieldsFor(const CaseConfig&) {
    return {"h", "total_head", "theta", "saturation", "conductivity", "darcy_flux"};
  }
  // The table's monitors and those of the flow through each boundary (boundaryFlowMonitor).
  std::optional<double> monitor(const std::string& name) const override;
  // The names monitor() answers (richards_output.cpp), in the order of its table.
  static std::vector<std::string> monitorNames();
  bool setInitialState(double time) override;
  bool writeProfile(double time, const std::filesystem::path& folder) override;

  // Advances h over [context.time, context.time + context.dt] in adaptive substeps.
  void advance(const StepContext& context);
  // θ, S_w, K, h + z and the cell-centred Darcy flux from the current h.
  void updateDiagnostics();

  struct Balance {
    double storage_change = 0.0;  // m³ (m² per unit width in 2-D)
    double net_inflow = 0.0;      // through boundary faces and fixed cells
    double gross_exchange = 0.0;  // Σ |face flux| Δt, the scale of mass-balance errors
    // The same water by term: the volume that entered and left through each boundary (the
    // sides, then the patches, then the sources: boundaryNames()) and the net volume the fixed
    // cells added.
    std::vector<double> inflow_volume, outflow_volume;
    double source_volume = 0.0;
  };
  const Balance& cumulativeBalance() const { return total_; }
  double massBalanceRatio() const;
  long long nonlinearIterationsTotal() const { return nonlinear_total_; }
  long long substepsTotal() const { return substeps_total_; }
  long long rejectedTotal() const { return rejected_total_; }
  // Total water volume Σ θ V (collective).
  double waterVolume() const;
  // h along the vertical line nearest to `at` (x, or x and y), bottom to top, on every rank.
  std::vector<double> columnHeads(const std::array<double, 2>& at) const;
  // Inflow rate through the faces of one side (index as CaseConfig::boundaries) at the end of
  // the last substep, m³/s (m²/s per unit width in 2-D).
  double sideInflow(int side) const { return side_inflow_[static_cast<std::size_t>(side)]; }
  // The boundaries of the water balance, by index: the six sides (x_min, x_max, y_min, y_max,
  // z_min, z_max; a 2-D case's y sides carry nothing), then the named patches, then the sources
  // (richards.sources). A side's flows include those of its patches.
  std::vector<std::string> boundaryNames() const;
  // Cumulative storage change minus every term of the balance (m³): zero up to round-off.
  double balanceResidual() const;
  // Every cell's h on every rank, x fastest (small grids: one value per cell per rank).
  std::vector<double> allHeads() const { return gatherCells(*h_); }
  // Top of the highest seepage face that currently discharges (collective); NaN if none.
  double exitPoint() const;
  // Where the phreatic surface meets the seepage faces (collective): above the highest
  // discharging face of each column of them, the h = 0 crossing between its cell and the cell
  // above (seepageExitHeight); the highest over the columns; NaN if none discharges.
  double exitHeight() const;
  // The number of cells of each source (richards.sources), over all ranks.
  const std::vector<long long>& sourceCellCounts() const { return source_count_; }

 private:
  struct MonitorEntry {
    std::string_view name;
    double (*value)(const RichardsSolver&);
  };
  static std::span<const MonitorEntry> monitorTable();

  struct FaceFlux {
    double q = 0.0;         // inflow into the cell, m³/s
    double dq_cell = 0.0;   // dq / dh_cell (full derivative)
    double dq_other = 0.0;  // dq / dh_neighbour (interior faces)
    double k_cell = 0.0;    // the K_f A / d part of dq_cell (Picard)
    double k_other = 0.0;
    bool boundary = false;
    bool seepage_active = false;
    bool ponded = false;  // an atmospheric face held at its ponding head
    double runoff = 0.0;  // its rain that does not enter, m³/s
    int side = -1;        // of a boundary face
    int patch = -1;       // its patch (index in RichardsConfig::patches), -1 if none
    // A rotated tensor's cross flux depends on the tangential neighbours of the cell and of
    // its neighbour: dq / dh of each (the same for Newton and Picard: linear in h, K lagged).
    int cross_count = 0;
    std::array<GridIndex, 4> cross_cell{};
    std::array<double, 4> cross_dq{};
  };

  void buildSolver();
  // A rotated tensor's cross flux K A_xz ∂H/∂t through the face of owned cell c on `axis`
  // (t the other axis, 2-D), added to f: for an interior face with neighbour nb (the arithmetic
  // mean of the two cells' K A_xz, the mean of their centred tangential gradients), or for a
  // boundary face held at a head (nb null: the cell's own).
  void addCrossFlux(const ConstFieldView& h, const GridIndex& c, const GridIndex* nb, int axis,
                    bool high, FaceFlux& f) const;
  // ∂H/∂t in cell c along `axis` (centred, one-sided at the domain's edge) and its weights.
  struct TangentialGradient {
    double value = 0.0;
    int count = 0;  // 0 in a grid one cell wide along the axis, else 2
    std::array<GridIndex, 2> cell{};
    std::array<double, 2> weight{};
  };
  TangentialGradient tangentialGradient(const ConstFieldView& h, const GridIndex& c,
                                        int axis) const;
  bool solveStep(double t_new, double dt);
  std::string failureDiagnosis(int snes_reason) const;
  void loadIterate(Vec x);
  FaceFlux faceFlux(const ConstFieldView& h, const GridIndex& c, int axis, bool high,
                    double t) const;
  void residual(Vec x, Vec f);
  void jacobian(Vec x, Mat j);
  void accumulateBalance(double dt, Balance& step) const;
  Balance emptyBalance() const;
  static void addBalance(const Balance& step, Balance& total);
  std::vector<double> gatherCells(const Field& field) const;
  std::size_t ghostedIndex(const GridIndex& p) const;
  std::size_t ownedIndex(const GridIndex& p) const;
  bool inside(const GridIndex& p) const;
  // The patch of side `side` that holds the face of cell c on it, -1 if none.
  int patchAt(int side, int axis, const GridIndex& c) const;
  double zOf(const GridIndex& p) const { return grid_.cellCentre(vertical_, p[vertical_]); }
  // The inflow of source s into one of its cells at head h, over the substep being solved.
  SourceFlow sourceFlow(std::size_t s, double h) const;
  // The balance index of source s (boundaryNames()).
  std::size_t sourceBalanceIndex(std::size_t s) const { return 6 + richards_.patches.size() + s; }

  static PetscErrorCode residualCallback(SNES, Vec x, Vec f, void* context);
  static PetscErrorCode jacobianCallback(SNES, Vec x, Mat a, Mat p, void* context);
  static PetscErrorCode convergenceCallback(SNES snes, PetscInt it, PetscReal, PetscReal, PetscReal,
                                            SNESConvergedReason* reason, void* ctx);

  const CaseConfig& config_;
  const RichardsConfig& richards_;
  FieldSet& fields_;
  const Grid& grid_;
  int dim_, vertical_;
  bool newton_;
  RichardsForm form_;
  int iterations_low_, iterations_high_;  // Δt control thresholds (numerics, 0 resolved)
  FaceConductivity face_rule_;            // decided once: faceFlux runs per face per residual
  std::vector<SoilHydraulics> soils_;     // by index (a rotated soil's anisotropy: A_xx, A_zz)
  std::vector<double> cross_factor_;      // by soil: A_xz of a rotated tensor, else 0
  bool rotated_ = false;                  // some soil has an anisotropy_angle (2-D)
  std::vector<int> soil_of_;              // per ghosted cell (geometry, so ghosts too)
  std::vector<SoilPoint> point_;          // per ghosted cell, at the current iterate
  std::vector<double> fixed_value_;       // per owned cell: head to hold, NaN if free
  std::array<std::vector<int>, 6> side_patches_;  // per side, its patches' indices
  // Per source (richards.sources): its owned cells that are not fixed, and its cells on all ranks.
  std::vector<std::vector<GridIndex>> source_cells_;
  std::vector<long long> source_count_;
  std::vector<char> mixed_;        // per owned cell: mixed form this substep (switching)
  std::vector<double> theta_old_;  // per owned cell: θ(h^n) of the substep
  Field* h_ = nullptr;
  Field* h_old_ = nullptr;
  Field* iterate_ = nullptr;
  Field* h_previous_ = nullptr;  // h at the start of the last accepted substep (predictor)
  double dt_previous_ = 0.0;     // its Δt; 0 before the first
  bool restored_ = false;        // restoreCheckpointScalars ran: the next prepare() keeps all
  bool iterate_loaded_ = false;  // iterate_ and point_ hold a loaded iterate
  DM matrix_dm_ = nullptr;       // star stencil, same layout as the grid's cell DMDA
  Mat jacobian_ = nullptr;
  Vec residual_vec_ = nullptr;
  SNES snes_ = nullptr;
  double t_new_ = 0.0, dt_ = 0.0;  // of the substep being solved
  double dt_next_ = 0.0;
  Balance total_, last_step_;
  long long nonlinear_total_ = 0, substeps_total_ = 0, rejected_total_ = 0;
  long long step_nonlinear_ = 0, step_linear_ = 0, step_substeps_ = 0;
  double seepage_outflow_ = 0.0;
  double runoff_ = 0.0;
  long long ponded_faces_ = 0;
  std::array<double, 6> side_inflow_{};
  // By boundary (boundaryNames()), at the end of the last substep, m³/s (m²/s per unit width in
  // 2-D), both >= 0: the sum over the faces where water enters, and where it leaves.
  std::vector<double> inflow_rate_, outflow_rate_;
  long long mixed_cells_ = 0;
  std::string last_failure_;  // failureDiagnosis of the last failed substep
};

// The exit point of one column of seepage faces: the cell of its highest discharging face has
// its centre at z_s and head h_s >= 0, the cell above (dz higher) h_above. Linear in h between
// the centres where h_above < 0; that cell's centre where h_above >= 0 (saturated, but its face
// takes no outflow: the last point known saturated). Without a cell above (the top row), the
// hydrostatic rise h_s capped at the top face, as the phreatic surface is drawn.
double seepageExitHeight(double z_s, double dz, double h_s, std::optional<double> h_above);

// Where a profile of (depth, value) pairs ascending in depth first drops below `level`, linear
// between points; NaN if it never does. Front positions for the verification checks.
double firstCrossing(const std::vector<std::pair<double, double>>& profile, double level);

}  // namespace granflow
