#pragma once
// The error that stops a run which cannot continue: a field became NaN/Inf or a solve failed.
// The message names what failed; the driver adds the step and time, rolls the state back and
// keeps the last good checkpoint.

#include <stdexcept>

namespace granflow {

class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace granflow
