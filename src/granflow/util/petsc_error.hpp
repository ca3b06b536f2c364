#pragma once
// PETSc error codes turned into C++ exceptions, so a failed call anywhere unwinds to the front end
// with its message (and the run can still write a checkpoint or a clear error).

#include <petscsys.h>

#include <stdexcept>
#include <string>

namespace granflow {

class PetscFailure : public std::runtime_error {
 public:
  PetscFailure(const std::string& message, PetscErrorCode code)
      : std::runtime_error(message), code_(code) {}
  PetscErrorCode code() const { return code_; }

 private:
  PetscErrorCode code_;
};

[[noreturn]] void throwPetscFailure(PetscErrorCode code, const char* expression, const char* file,
                                    int line);

// Makes PETSc return error codes quietly instead of printing its own traceback; the exceptions
// carry the message instead. Call once after PetscInitialize.
void usePetscExceptions();

}  // namespace granflow

#define GF_PETSC(expression)                                                          \
  do {                                                                                \
    const PetscErrorCode gf_petsc_code_ = (expression);                               \
    if (gf_petsc_code_ != 0)                                                          \
      ::granflow::throwPetscFailure(gf_petsc_code_, #expression, __FILE__, __LINE__); \
  } while (0)
