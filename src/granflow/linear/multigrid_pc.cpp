#include "granflow/linear/multigrid_pc.hpp"

#include "granflow/linear/distributed_multigrid.hpp"
#include "granflow/linear/structured_multigrid.hpp"
#include "granflow/util/petsc_error.hpp"

// PETSc's constructor of PCSHELL: exported by libpetsc, declared only in its private headers.
extern "C" PetscErrorCode PCCreate_Shell(PC pc);

namespace granflow {
namespace {

// The attached V-cycle, composed on the PC (PCShellSetContext/GetContext accept only a PC whose
// type name is "shell").
constexpr char kContextKey[] = "granflow_mg_context";

template <typename Multigrid>
PetscErrorCode applyMultigrid(PC pc, Vec x, Vec y) {
  PetscObject container = nullptr;
  PetscCall(PetscObjectQuery(reinterpret_cast<PetscObject>(pc), kContextKey, &container));
  PetscCheck(container, PetscObjectComm(reinterpret_cast<PetscObject>(pc)),
             PETSC_ERR_ARG_WRONGSTATE, "PC %s has no V-cycle attached", kMultigridPCType);
  void* context = nullptr;
  PetscCall(PetscContainerGetPointer(reinterpret_cast<PetscContainer>(container), &context));
  auto* mg = static_cast<Multigrid*>(context);
  return applyOnArrays(x, y, [mg](const PetscScalar* in, PetscScalar* out) { mg->apply(in, out); });
}

PetscErrorCode applyNothing(PC pc, Vec, Vec) {
  SETERRQ(PetscObjectComm(reinterpret_cast<PetscObject>(pc)), PETSC_ERR_ARG_WRONGSTATE,
          "PC %s has no V-cycle attached: the solver could not build one for this grid and "
          "these options",
          kMultigridPCType);
}

PetscErrorCode createMultigridPC(PC pc) {
  PetscCall(PCCreate_Shell(pc));
  PetscCall(PCShellSetApply(pc, applyNothing));
  return 0;
}

template <typename Multigrid>
void attach(PC pc, Multigrid& multigrid) {
  registerMultigridPC();
  GF_PETSC(PCSetType(pc, kMultigridPCType));
  PetscContainer container = nullptr;
  GF_PETSC(PetscContainerCreate(PetscObjectComm(reinterpret_cast<PetscObject>(pc)), &container));
  GF_PETSC(PetscContainerSetPointer(container, &multigrid));
  GF_PETSC(PetscObjectCompose(reinterpret_cast<PetscObject>(pc), kContextKey,
                              reinterpret_cast<PetscObject>(container)));
  GF_PETSC(PetscContainerDestroy(&container));  // the PC holds its reference
  GF_PETSC(PCShellSetApply(pc, applyMultigrid<Multigrid>));
}

}  // namespace

void registerMultigridPC() {
  GF_PETSC(PCRegister(kMultigridPCType, createMultigridPC));
}

bool isMultigridPC(PC pc) {
  PetscBool match = PETSC_FALSE;
  GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), kMultigridPCType, &match));
  return match == PETSC_TRUE;
}

bool hasMultigridAttached(PC pc) {
  PetscObject container = nullptr;
  GF_PETSC(PetscObjectQuery(reinterpret_cast<PetscObject>(pc), kContextKey, &container));
  return isMultigridPC(pc) && container != nullptr;
}

PetscErrorCode declareMultigridOptions(PetscOptionItems* items, MultigridOptionValues& v) {
  // PetscOptionsInt with the block passed in (the macro takes it from the caller's scope).
  PetscCall(PetscOptionsInt_Private(
      items, "-pc_smg_smooths", "V-cycle: Gauss-Seidel sweeps before and after the correction",
      nullptr, v.smooths, &v.smooths, nullptr, PETSC_MIN_INT, PETSC_MAX_INT));
  PetscCall(PetscOptionsInt_Private(
      items, "-pc_smg_coarse_cells", "V-cycle: coarsen while the grid has more points than this",
      nullptr, v.coarse_cells, &v.coarse_cells, nullptr, PETSC_MIN_INT, PETSC_MAX_INT));
  PetscCall(PetscOptionsInt_Private(
      items, "-pc_smg_gather_cells",
      "V-cycle on several ranks: gather a level this small to every rank", nullptr, v.gather_cells,
      &v.gather_cells, nullptr, PETSC_MIN_INT, PETSC_MAX_INT));
  return 0;
}

void setMultigridPC(PC pc, StructuredMultigrid& multigrid) {
  attach(pc, multigrid);
}

void setMultigridPC(PC pc, DistributedMultigrid& multigrid) {
  attach(pc, multigrid);
}

}  // namespace granflow
