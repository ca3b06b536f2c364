// Time series of boundary values (time_series.hpp).

#include "granflow/case/time_series.hpp"

#include <algorithm>
#include <cstdio>

namespace granflow {

double TimeSeriesConfig::at(double t) const {
  if (t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  const auto i = static_cast<std::size_t>(upper - times.begin());  // t_{i-1} <= t < t_i
  const double a = values[i - 1], b = values[i];
  if (interpolation == SeriesInterpolation::Step || a == b) return a;
  const double w = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return (1.0 - w) * a + w * b;
}

double TimeSeriesConfig::meanOver(double t0, double t1) const {
  if (!(t1 > t0)) return at(t1);
  // The pieces of [t0, t1] between the rows inside it: on each, v is linear (or constant).
  std::vector<double> knots{t0};
  for (double t : times)
    if (t > t0 && t < t1) knots.push_back(t);
  knots.push_back(t1);
  const bool step = interpolation == SeriesInterpolation::Step;
  const double first = at(t0);
  double integral = 0.0;
  bool constant = true;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double a = at(knots[k]), b = step ? a : at(knots[k + 1]);
    constant = constant && a == first && b == first;
    integral += 0.5 * (a + b) * (knots[k + 1] - knots[k]);
  }
  return constant ? first : integral / (t1 - t0);
}

std::string seriesCoverageProblem(const TimeSeriesConfig& series, double start, double end) {
  if (series.empty()) return "it has no rows";
  if (series.times.front() <= start && series.times.back() >= end) return "";
  char text[200];
  std::snprintf(text, sizeof text, "covers t = %.6g to %.6g s, not the whole run, %.6g to %.6g s",
                series.times.front(), series.times.back(), start, end);
  return text;
}

}  // namespace granflow
