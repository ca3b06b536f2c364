// Sources and sinks of the Richards solver (physics/groundwater_sources.hpp), Thiem's drawdown,
// and the seepage exit point interpolated inside a face (solvers/richards.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granflow/physics/groundwater_sources.hpp"
#include "granflow/solvers/richards.hpp"

namespace granflow {
namespace {

// A well shares its rate equally among its cells; it does not depend on h.
TEST(GroundwaterSources, WellSharesItsRate) {
  const SourceFlow f = wellFlow(-3e-4, 6);
  EXPECT_DOUBLE_EQ(f.q, -5e-5);
  EXPECT_EQ(f.dq, 0.0);
}

// A drain takes C/N (h − h_d) above its head and nothing at or below it (no inflow ever).
TEST(GroundwaterSources, DrainTakesTheExcessOverItsHead) {
  const SourceFlow saturated = drainFlow(2e-3, 4, 0.3, 0.1);
  EXPECT_DOUBLE_EQ(saturated.q, -5e-4 * 0.2);
  EXPECT_DOUBLE_EQ(saturated.dq, -5e-4);
  for (double h : {0.1, 0.0, -2.0}) {
    const SourceFlow dry = drainFlow(2e-3, 4, h, 0.1);
    EXPECT_EQ(dry.q, 0.0) << h;
    EXPECT_EQ(dry.dq, 0.0) << h;
  }
  // Continuous at the head: the flow goes to zero as h comes down to it.
  EXPECT_NEAR(drainFlow(2e-3, 4, 0.1 + 1e-9, 0.1).q, 0.0, 1e-12);
}

// s(r) = Q/(2πT) ln(R/r): zero at R, Q/(2πT) per e-fold of r.
TEST(GroundwaterSources, ThiemDrawdown) {
  EXPECT_EQ(thiemDrawdown(1e-3, 1e-4, 50.0, 50.0), 0.0);
  const double fold = 1e-3 / (2.0 * std::numbers::pi * 1e-4);
  EXPECT_NEAR(thiemDrawdown(1e-3, 1e-4, 50.0, 50.0 / std::exp(1.0)), fold, 1e-12 * fold);
  EXPECT_NEAR(thiemDrawdown(1e-3, 1e-4, 50.0, 5.0) - thiemDrawdown(1e-3, 1e-4, 50.0, 10.0),
              fold * std::log(2.0), 1e-12 * fold);
}

// The conformal radius of the square of half-width L about its centre is 1.0787052 L (the
// Schwarz-Christoffel constant), between the inscribed circle's radius L and the circumscribed
// one's √2 L.
TEST(GroundwaterSources, SquareConformalRadius) {
  EXPECT_NEAR(squareConformalRadius(1.0), 1.0787052, 2e-7);
  EXPECT_GT(squareConformalRadius(3.0), 3.0);
  EXPECT_LT(squareConformalRadius(3.0), 3.0 * std::sqrt(2.0));
}

// The exit point of a column of seepage faces: the h = 0 crossing between the centres of the
// last saturated cell and the one above, linear in h.
TEST(GroundwaterSources, SeepageExitHeightInsideTheFace) {
  EXPECT_DOUBLE_EQ(seepageExitHeight(1.0, 0.2, 0.05, -0.15), 1.0 + 0.25 * 0.2);
  EXPECT_DOUBLE_EQ(seepageExitHeight(1.0, 0.2, 0.0, -0.2), 1.0);
  // The cell above saturated but not discharging: its centre, the last point known saturated.
  EXPECT_DOUBLE_EQ(seepageExitHeight(1.0, 0.2, 0.05, 0.01), 1.2);
  // The top row: the hydrostatic rise, capped at the top face.
  EXPECT_DOUBLE_EQ(seepageExitHeight(1.0, 0.2, 0.04, std::nullopt), 1.04);
  EXPECT_DOUBLE_EQ(seepageExitHeight(1.0, 0.2, 0.5, std::nullopt), 1.1);
}

}  // namespace
}  // namespace granflow
