#pragma once
// Wall time the driver spends outside the solver's stages, by name: the set-up, the choice of
// Δt, the copy of the state for a rollback, the finite-value check, and each kind of output.
// The run log lists them after the stages' "time in" lines, and what neither covers, so that no
// part of a run's wall time goes unnamed.

#include <mpi.h>

#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace granflow {

class DriverTimers {
 public:
  // Names are looked up, not built: timing a call each step allocates nothing.
  void add(std::string_view name, double seconds) {
    for (auto& [n, s] : seconds_)
      if (n == name) {
        s += seconds;
        return;
      }
    seconds_.emplace_back(std::string(name), seconds);
  }
  // Runs f() and adds its wall time to `name`.
  template <typename F>
  decltype(auto) time(std::string_view name, F&& f) {
    struct Stop {
      DriverTimers& timers;
      std::string_view name;
      double start;
      ~Stop() { timers.add(name, MPI_Wtime() - start); }
    } stop{*this, name, MPI_Wtime()};
    return f();
  }
  double total() const {
    double sum = 0.0;
    for (const auto& entry : seconds_) sum += entry.second;
    return sum;
  }
  // "driver/<name>: 1.234 s (5.6 % of the wall time)", in the order first timed.
  std::vector<std::string> lines(double wall) const {
    std::vector<std::string> out;
    for (const auto& [name, seconds] : seconds_)
      out.push_back(line("driver/" + name, seconds, wall));
    return out;
  }
  static std::string line(const std::string& name, double seconds, double wall) {
    char text[240];
    std::snprintf(text, sizeof text, "%s: %.3f s (%.1f %% of the wall time)", name.c_str(), seconds,
                  wall > 0.0 ? 100.0 * seconds / wall : 0.0);
    return text;
  }

 private:
  std::vector<std::pair<std::string, double>> seconds_;
};

}  // namespace granflow
