#pragma once
// The structured V-cycles (StructuredMultigrid on one rank, DistributedMultigrid on several) as a
// PETSc preconditioner type of their own, "granflow_mg", for the pressure and the implicit
// viscous solves. It is the default of both (pressure_poisson.hpp, viscous_diffusion.hpp), and
// `-<prefix>pc_type granflow_mg` (-ns_pc_type, -viscous_pc_type, ...) asks for it explicitly.
//
// The type is a PCSHELL underneath (PETSc's public interface gives no other way to a PC's
// operations): its apply is y = B x of the V-cycle object attached by setMultigridPC, which the
// solver that owns the PC builds from its grid and options. A PC set to granflow_mg with no
// V-cycle attached (only the options asked for it, and the solver cannot build one) applies
// nothing and fails with PETSc error 73 (object in wrong state).

#include <petscksp.h>

namespace granflow {

struct StructuredMultigrid;  // structured_multigrid.hpp
class DistributedMultigrid;  // distributed_multigrid.hpp

inline constexpr char kMultigridPCType[] = "granflow_mg";

// PCRegister of granflow_mg; after PetscInitialize, before any PC of that type is set up (the
// solvers call it before they create their KSPs, sim/case_check before it tries the options).
// Calling it again is harmless.
void registerMultigridPC();

// Whether `pc` is of type granflow_mg.
bool isMultigridPC(PC pc);
// Whether a V-cycle is attached to `pc` (of type granflow_mg).
bool hasMultigridAttached(PC pc);

// Sets `pc` to granflow_mg applying `multigrid` (which must outlive the PC's use of it).
void setMultigridPC(PC pc, StructuredMultigrid& multigrid);
void setMultigridPC(PC pc, DistributedMultigrid& multigrid);

// The V-cycle's options shared by the pressure and the viscous solves, under their prefix.
struct MultigridOptionValues {
  PetscInt smooths = 2;          // -pc_smg_smooths
  PetscInt coarse_cells = 256;   // -pc_smg_coarse_cells
  PetscInt gather_cells = 1024;  // -pc_smg_gather_cells
};
// Declares them, with `v` as their defaults, inside a PetscOptionsBegin block (`items`: the
// block's PetscOptionsObject).
PetscErrorCode declareMultigridOptions(PetscOptionItems* items, MultigridOptionValues& v);

// y = f(in, out) on the arrays of two vectors of the same layout (a shell operator's product).
template <typename F>
PetscErrorCode applyOnArrays(Vec x, Vec y, F&& f) {
  const PetscScalar* in = nullptr;
  PetscScalar* out = nullptr;
  PetscCall(VecGetArrayRead(x, &in));
  PetscCall(VecGetArray(y, &out));
  f(in, out);
  PetscCall(VecRestoreArray(y, &out));
  PetscCall(VecRestoreArrayRead(x, &in));
  return 0;
}

}  // namespace granflow
