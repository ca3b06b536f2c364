#pragma once
// A one-line progress report (simulated time, Δt, steps/s, ETA) redrawn in place at most twice a
// second when standard output is a terminal, so logs and CI output stay clean. Without a
// terminal (a batch job) the same report goes to `log_line` (the run log) every
// `log_interval_s` seconds of wall time instead, so a long run shows it is alive.

#include <chrono>
#include <functional>
#include <string>

namespace granflow {

class ProgressLine {
 public:
  ProgressLine(bool enabled, double start_time, double end_time,
               std::function<void(const std::string&)> log_line = {}, double log_interval_s = 10);
  void update(double time, double dt, long long step);
  void finish();  // ends the line
  // A restarted run: the ETA counts from here.
  void restartAt(double time) { start_time_ = time; }

 private:
  std::string report(double time, double dt, long long step, double elapsed) const;
  bool enabled_;
  std::function<void(const std::string&)> log_line_;
  double log_interval_s_;
  bool drawn_ = false;
  double start_time_, end_time_;
  long long first_step_ = -1;
  std::chrono::steady_clock::time_point started_, last_draw_;
};

}  // namespace granflow
