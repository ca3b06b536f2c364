#include "granflow/util/petsc_error.hpp"

#include <string>

namespace granflow {

void throwPetscFailure(PetscErrorCode code, const char* expression, const char* file, int line) {
  const char* text = nullptr;
  char* specific = nullptr;
  PetscErrorMessage(code, &text, &specific);
  std::string message = "PETSc error " + std::to_string(static_cast<int>(code));
  if (text) message += std::string(" (") + text + ")";
  if (specific && *specific) message += std::string(": ") + specific;
  message += std::string(" in ") + expression + " at " + file + ":" + std::to_string(line);
  throw PetscFailure(message, code);
}

void usePetscExceptions() {
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
}

}  // namespace granflow
