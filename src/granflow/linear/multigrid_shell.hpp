#pragma once
// PCSHELL apply of the structured V-cycles (StructuredMultigrid, DistributedMultigrid): y = B x,
// for the pressure and the implicit viscous solves. The shell's context is the V-cycle object.

#include <petscksp.h>

namespace granflow {

template <typename Multigrid>
PetscErrorCode applyMultigridShell(PC pc, Vec x, Vec y) {
  void* context = nullptr;
  PetscCall(PCShellGetContext(pc, &context));
  auto* mg = static_cast<Multigrid*>(context);
  const PetscScalar* in = nullptr;
  PetscScalar* out = nullptr;
  PetscCall(VecGetArrayRead(x, &in));
  PetscCall(VecGetArray(y, &out));
  mg->apply(in, out);
  PetscCall(VecRestoreArray(y, &out));
  PetscCall(VecRestoreArrayRead(x, &in));
  return 0;
}

}  // namespace granflow
