#pragma once
// The arithmetic of the run's clock, as pure functions (unit-tested in tests/unit/test_sim_parts).
//
// Times of events (frames, checkpoints, profiles, the end) are landed on exactly, so two times
// are "the same" when they differ by round-off only. That tolerance must scale with the time
// step, not with the end time alone: with 1e-10 · time.end, a case with time.end = 1e9 took
// 0.1 s steps against a max_dt of 0.005 s, because every event within 0.1 s looked reached.

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <string>

namespace granflow {

// The tolerance for comparing times of a run that ends at `end` with steps of at most `max_dt`:
// far below any step, and above the round-off of times up to `end`.
inline double timeTolerance(double end, double max_dt) {
  return std::max(1e-10 * std::min(end, max_dt), 8.0 * DBL_EPSILON * end);
}

// The step from `time` towards the next event at `target` (> time), at most `bound` (the
// smaller of max_dt and the stability limit): the whole way when it is within reach, else
// `bound`. A step is stretched past `bound` only by round-off (1e-12 of it), so that times
// accumulated in steps of `bound` land on an event instead of leaving a sliver before it.
inline double stepTowards(double time, double target, double bound) {
  const double remaining = target - time;
  if (remaining <= bound * (1.0 + 1e-12)) return remaining;
  return bound;
}

// A time in messages and logs: "0.25", "1e+09".
inline std::string formatTime(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", t);
  return buffer;
}

}  // namespace granflow
