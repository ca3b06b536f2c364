// Time series of boundary values (case/time_series.hpp): linear and step interpolation, a
// constant stretch exact to the bit, and the coverage the parser demands.

#include <gtest/gtest.h>

#include "granflow/case/time_series.hpp"

namespace granflow {
namespace {

TEST(TimeSeries, LinearBetweenRows) {
  const TimeSeriesConfig series{{0.0, 10.0, 30.0}, {1.0, 3.0, -1.0}, "test"};
  EXPECT_DOUBLE_EQ(series.at(5.0), 2.0);
  EXPECT_DOUBLE_EQ(series.at(20.0), 1.0);
  EXPECT_EQ(series.at(10.0), 3.0);  // a row's own time gives its value exactly
  EXPECT_EQ(series.at(30.0), -1.0);
}

TEST(TimeSeries, StepHoldsEachRowUntilTheNext) {
  TimeSeriesConfig series{{0.0, 10.0, 30.0}, {1.0, 3.0, -1.0}, "test"};
  series.interpolation = SeriesInterpolation::Step;
  EXPECT_EQ(series.at(0.0), 1.0);
  EXPECT_EQ(series.at(9.999), 1.0);
  EXPECT_EQ(series.at(10.0), 3.0);
  EXPECT_EQ(series.at(29.0), 3.0);
}

// (1 − w) v + w v differs from v in the last bit for many v and w; a constant stretch must not.
TEST(TimeSeries, ConstantStretchIsExact) {
  const double v = 0.35;
  const TimeSeriesConfig series{{0.0, 7200.0}, {v, v}, "test"};
  int inexact_blend = 0;
  for (int n = 1; n < 1000; ++n) {
    const double t = 7.2 * n, w = t / 7200.0;
    EXPECT_EQ(series.at(t), v) << t;
    if ((1.0 - w) * v + w * v != v) ++inexact_blend;
  }
  EXPECT_GT(inexact_blend, 0);  // the reason for the rule
}

// The mean over an interval is the exact integral: trapezoids across rows, rectangles for step.
TEST(TimeSeries, MeanOverAnInterval) {
  TimeSeriesConfig series{{0.0, 10.0, 30.0}, {1.0, 3.0, -1.0}, "test"};
  // ∫_5^20 = (2 + 3) / 2 * 5 + (3 + 1) / 2 * 10 = 32.5
  EXPECT_NEAR(series.meanOver(5.0, 20.0), 32.5 / 15.0, 1e-15);
  EXPECT_EQ(series.meanOver(10.0, 10.0), 3.0);  // an empty interval: the value there
  series.interpolation = SeriesInterpolation::Step;
  // 1 over [5, 10), 3 over [10, 20): (5 + 30) / 15
  EXPECT_NEAR(series.meanOver(5.0, 20.0), 35.0 / 15.0, 1e-15);
  const TimeSeriesConfig flat{{0.0, 50.0, 100.0}, {0.1, 0.1, 0.1}, "test"};
  for (double t0 : {0.0, 3.3, 49.9})
    EXPECT_EQ(flat.meanOver(t0, t0 + 7.7), 0.1) << t0;  // constant: exactly the value
}

TEST(TimeSeries, CoverageOfTheRun) {
  const TimeSeriesConfig series{{0.0, 100.0}, {1.0, 2.0}, "test"};
  EXPECT_EQ(seriesCoverageProblem(series, 0.0, 100.0), "");
  EXPECT_EQ(seriesCoverageProblem(series, 0.0, 50.0), "");
  EXPECT_NE(seriesCoverageProblem(series, 0.0, 100.5)
                .find("covers t = 0 to 100 s, not the whole run, 0 to 100.5 s"),
            std::string::npos);
  const TimeSeriesConfig late{{5.0, 200.0}, {1.0, 2.0}, "test"};
  EXPECT_NE(seriesCoverageProblem(late, 0.0, 100.0), "");
}

}  // namespace
}  // namespace granflow
