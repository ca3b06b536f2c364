#include "granflow/sim/progress_line.hpp"

#include <unistd.h>

#include <cstdio>

namespace granflow {

ProgressLine::ProgressLine(bool enabled, double start_time, double end_time)
    : enabled_(enabled && isatty(STDOUT_FILENO)),
      start_time_(start_time),
      end_time_(end_time),
      started_(std::chrono::steady_clock::now()),
      last_draw_(started_) {}

void ProgressLine::update(double time, double dt, long long step) {
  if (!enabled_) return;
  if (first_step_ < 0) first_step_ = step;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(500)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  const double rate = elapsed > 0 ? static_cast<double>(step - first_step_) / elapsed : 0.0;
  const double done = (time - start_time_) / (end_time_ - start_time_);
  const double eta = done > 0 ? elapsed * (1.0 - done) / done : 0.0;
  std::printf("\r  t = %.5g s  dt = %.3g s  step %lld  %.1f steps/s  ETA %.0f s   ", time, dt, step,
              rate, eta);
  std::fflush(stdout);
  drawn_ = true;
}

void ProgressLine::finish() {
  if (drawn_) std::printf("\n");
  drawn_ = false;
}

}  // namespace granflow
