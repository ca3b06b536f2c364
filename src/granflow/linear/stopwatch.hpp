#pragma once
// Wall time of the linear solvers' phases (assembly, set-up, solve), for their timing accessors.

#include <chrono>

namespace granflow {

inline double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace granflow
