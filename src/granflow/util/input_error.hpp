#pragma once
// An error in what the user gave, other than the case file's text (that is CaseError): a command
// line that names a missing checkpoint, a run folder that exists or is in use, a checkpoint of
// another run. The front end exits with code 2 (bad input) for it, 1 for other failures.

#include <stdexcept>

namespace granflow {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace granflow
