#include "granflow/sim/progress_line.hpp"

#include <unistd.h>

#include <cstdio>

namespace granflow {

ProgressLine::ProgressLine(bool enabled, double start_time, double end_time,
                           std::function<void(const std::string&)> log_line, double log_interval_s)
    : enabled_(enabled && isatty(STDOUT_FILENO)),
      log_line_(enabled_ ? nullptr : std::move(log_line)),
      log_interval_s_(log_interval_s),
      start_time_(start_time),
      end_time_(end_time),
      started_(std::chrono::steady_clock::now()),
      last_draw_(started_) {}

std::string ProgressLine::report(double time, double dt, long long step, double elapsed) const {
  const double rate = elapsed > 0 ? static_cast<double>(step - first_step_) / elapsed : 0.0;
  const double done = (time - start_time_) / (end_time_ - start_time_);
  const double eta = done > 0 ? elapsed * (1.0 - done) / done : 0.0;
  char text[160];
  std::snprintf(text, sizeof text, "t = %.5g s  dt = %.3g s  step %lld  %.1f steps/s  ETA %.0f s",
                time, dt, step, rate, eta);
  return text;
}

void ProgressLine::update(double time, double dt, long long step) {
  if (!enabled_ && !log_line_) return;
  if (first_step_ < 0) first_step_ = step;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_draw_).count();
  if (since_last < (enabled_ ? 0.5 : log_interval_s_)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  if (!enabled_) {
    char wall[48];
    std::snprintf(wall, sizeof wall, "  wall %.0f s", elapsed);
    log_line_("progress: " + report(time, dt, step, elapsed) + wall);
    return;
  }
  std::printf("\r  %s   ", report(time, dt, step, elapsed).c_str());
  std::fflush(stdout);
  drawn_ = true;
}

void ProgressLine::finish() {
  if (drawn_) std::printf("\n");
  drawn_ = false;
}

}  // namespace granflow
