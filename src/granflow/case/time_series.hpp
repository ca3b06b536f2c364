#pragma once
// A boundary value given as rows (t_i, v_i), times strictly ascending (a Richards condition's
// `file` or `level_file`, docs/case-format.md). Between rows:
//
//   linear   v(t) = (1 − w) v_i + w v_{i+1},  w = (t − t_i) / (t_{i+1} − t_i)   (the default)
//   step     v(t) = v_i for t_i <= t < t_{i+1}  (held until the next row: rain events, pumping)
//
// A stretch with v_i = v_{i+1} gives exactly v_i, so a constant series equals the constant bit
// for bit. meanOver(t0, t1) = ∫ v dt / (t1 − t0), exact for both (trapezoids between the rows,
// rectangles for step), and again exactly v where v is constant over [t0, t1]: a flux
// condition takes it over each substep, so the water a series lets in does not depend on where
// the substeps fall. The case parser refuses a series that does not cover [0, time.end]; outside
// its rows at() holds the first or last value (never reached in a run).

#include <string>
#include <vector>

namespace granflow {

enum class SeriesInterpolation { Linear, Step };

struct TimeSeriesConfig {
  std::vector<double> times;
  std::vector<double> values;
  std::string file;  // where it was read from, for messages
  SeriesInterpolation interpolation = SeriesInterpolation::Linear;
  bool empty() const { return times.empty(); }
  double at(double t) const;
  double meanOver(double t0, double t1) const;  // at(t1) if t1 <= t0
};

// Empty if the rows cover [start, end]; else what is missing, for the parser's message.
std::string seriesCoverageProblem(const TimeSeriesConfig& series, double start, double end);

}  // namespace granflow
