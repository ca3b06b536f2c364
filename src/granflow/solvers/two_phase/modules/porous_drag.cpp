#include "granflow/solvers/two_phase/modules/porous_drag.hpp"

#include "granflow/solvers/porous_medium.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {

PorousDrag::PorousDrag(TwoPhaseState& state, PressureProjection& projection) : state_(state) {
  static PetscLogEvent event = -1;
  if (event < 0) {
    PetscClassId class_id = 0;
    GF_PETSC(PetscClassIdRegister("granflow porous", &class_id));
    GF_PETSC(PetscLogEventRegister("projection/porous_drag", class_id, &event));
  }
  projection.addCoefficientModel([this](double dt) {
    GF_PETSC(PetscLogEventBegin(event, 0, 0, 0, 0));
    apply(dt);
    GF_PETSC(PetscLogEventEnd(event, 0, 0, 0, 0));
  });
}

void PorousDrag::apply(double dt) {
  state_.porous->applyImplicitDrag(dt, state_.faceFields(state_.face_density), state_.velocities(),
                                   state_.writableFaceFields(state_.beta));
}

}  // namespace granflow
