#pragma once
// A one-line progress report (simulated time, Δt, steps/s, ETA) redrawn in place at most twice a
// second, and only when standard output is a terminal: logs and CI output stay clean.

#include <chrono>

namespace granflow {

class ProgressLine {
 public:
  ProgressLine(bool enabled, double start_time, double end_time);
  void update(double time, double dt, long long step);
  void finish();  // ends the line

 private:
  bool enabled_;
  bool drawn_ = false;
  double start_time_, end_time_;
  long long first_step_ = -1;
  std::chrono::steady_clock::time_point started_, last_draw_;
};

}  // namespace granflow
