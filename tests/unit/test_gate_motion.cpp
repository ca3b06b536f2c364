// Gate law of §4.6, eq 4.21 (physics/gate_motion.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/physics/gate_motion.hpp"

using namespace granflow;

namespace {
// Rébillout et al. with the fastest gate (Table 4.2): v0 = 9 m/s, t0 = 0.013 s.
const GateMotion kFastGate{GateMotion::TwoStage, 0.013, 9.0, 0.0};
}  // namespace

TEST(GateMotion, MatchesTheLipPositionsQuotedInSection484) {
  // eq 4.21, a = v0/t0: y = ½ a t0² + v0 (t − t0) = 0.0585 + 9 (t − 0.013) m.
  const double y_002 = gateLipHeight(kFastGate, 0.02);
  const double y_004 = gateLipHeight(kFastGate, 0.04);
  EXPECT_NEAR(y_002, 0.1215, 1e-12);
  EXPECT_NEAR(y_004, 0.3015, 1e-12);
  // §4.8.4: "at t = 0.02 s ... y = 0.12 m", "at t = 0.04 s ... y = 0.3 m".
  EXPECT_EQ(std::lround(100.0 * y_002), 12);
  EXPECT_EQ(std::lround(100.0 * y_004), 30);
  // §4.8.4: "At time t = 0.051 s, the gate is already cleared off" (columns up to H0 = 0.4 m).
  EXPECT_GT(gateLipHeight(kFastGate, 0.051), 0.4);
  // Acceleration stage: ½ a t², a = 9/0.013 m/s².
  EXPECT_NEAR(gateLipHeight(kFastGate, 0.01), 0.5 * (9.0 / 0.013) * 0.01 * 0.01, 1e-15);
  EXPECT_NEAR(gateLipVelocity(kFastGate, 0.01), 9.0 / 0.013 * 0.01, 1e-12);
  EXPECT_EQ(gateLipVelocity(kFastGate, 0.04), 9.0);
}

TEST(GateMotion, PositionAndVelocityAreContinuousAtT0) {
  const double t0 = kFastGate.t0, v0 = kFastGate.v0;
  EXPECT_NEAR(gateLipHeight(kFastGate, t0), 0.5 * v0 * t0, 1e-15);
  EXPECT_NEAR(gateLipVelocity(kFastGate, t0), v0, 1e-12);
  for (double eps : {1e-6, 1e-9, 1e-12}) {
    EXPECT_NEAR(gateLipHeight(kFastGate, t0 + eps), gateLipHeight(kFastGate, t0 - eps),
                2.0 * v0 * eps * (1.0 + 1e-6) + 1e-16);
    EXPECT_NEAR(gateLipVelocity(kFastGate, t0 + eps), gateLipVelocity(kFastGate, t0 - eps),
                v0 / t0 * eps * (1.0 + 1e-6) + 1e-12);
  }
}

TEST(GateMotion, ZeroAccelerationTimeIsUniformSpeed) {
  // Mangeney et al.: v0 = 2.3 m/s uniform (Table 4.2, t0 "-").
  const GateMotion two_stage{GateMotion::TwoStage, 0.0, 2.3, 0.1};
  const GateMotion uniform{GateMotion::UniformSpeed, 0.5 /* ignored */, 2.3, 0.1};
  for (double t : {0.0, 0.05, 0.1, 0.11, 0.2, 1.0}) {
    const double expected = t > 0.1 ? 2.3 * (t - 0.1) : 0.0;
    EXPECT_DOUBLE_EQ(gateLipHeight(two_stage, t), expected);
    EXPECT_DOUBLE_EQ(gateLipHeight(uniform, t), expected);
    EXPECT_EQ(gateLipVelocity(two_stage, t), t > 0.1 ? 2.3 : 0.0);
    EXPECT_EQ(gateLipVelocity(uniform, t), t > 0.1 ? 2.3 : 0.0);
  }
}

TEST(GateMotion, RestsOnTheBedBeforeItsStartTime) {
  const GateMotion delayed{GateMotion::TwoStage, 0.013, 9.0, 0.5};
  EXPECT_EQ(gateLipHeight(delayed, 0.0), 0.0);
  EXPECT_EQ(gateLipHeight(delayed, 0.5), 0.0);
  EXPECT_EQ(gateLipVelocity(delayed, 0.4), 0.0);
  EXPECT_NEAR(gateLipHeight(delayed, 0.54), 0.3015, 1e-12);
}

TEST(GateMotion, InstantaneousRemoval) {
  const GateMotion sudden{GateMotion::Instantaneous, 0.0, 0.0, 0.2};
  EXPECT_EQ(gateLipHeight(sudden, 0.1), 0.0);
  EXPECT_EQ(gateLipHeight(sudden, 0.2), kGateRemovedLipHeight);
  EXPECT_EQ(gateLipHeight(sudden, 5.0), kGateRemovedLipHeight);
  EXPECT_TRUE(std::isfinite(gateLipHeight(sudden, 5.0)));
  EXPECT_EQ(gateLipVelocity(sudden, 5.0), 0.0);
  EXPECT_EQ(coveredFraction(gateLipHeight(sudden, 0.3), 0.0, 1e3), 0.0);
  EXPECT_EQ(coveredFraction(gateLipHeight(sudden, 0.1), 0.0, 0.01), 1.0);
  EXPECT_EQ(gateTimeToReachHeight(sudden, 0.4), 0.2);
}

TEST(GateMotion, TimeToReachHeightInvertsThePosition) {
  for (const GateMotion& motion : {kFastGate, GateMotion{GateMotion::TwoStage, 0.013, 1.5, 0.25},
                                   GateMotion{GateMotion::UniformSpeed, 0.0, 2.3, 0.0}}) {
    for (double height : {1e-4, 0.005, 0.0585, 0.1, 0.4}) {
      const double t = gateTimeToReachHeight(motion, height);
      EXPECT_NEAR(gateLipHeight(motion, t), height, 1e-12);
    }
    EXPECT_EQ(gateTimeToReachHeight(motion, 0.0), motion.start_time);
  }
  EXPECT_TRUE(std::isinf(gateTimeToReachHeight(GateMotion{GateMotion::UniformSpeed, 0, 0, 0}, 1)));
}

TEST(GateMotion, Validation) {
  EXPECT_EQ(validationError(kFastGate), "");
  EXPECT_NE(validationError(GateMotion{GateMotion::TwoStage, 0.013, -1.0, 0.0}), "");
  EXPECT_NE(validationError(GateMotion{GateMotion::TwoStage, -0.1, 1.0, 0.0}), "");
  EXPECT_NE(validationError(GateMotion{GateMotion::UniformSpeed, 0.0, NAN, 0.0}), "");
  EXPECT_EQ(validationError(GateMotion{GateMotion::Instantaneous, 0.0, 0.0, 0.0}), "");
}

TEST(GateCoverage, FractionOfAFaceAboveTheLip) {
  // Face spans [0.1, 0.2] m.
  EXPECT_EQ(coveredFraction(0.0, 0.1, 0.2), 1.0);  // lip below the face: fully covered
  EXPECT_EQ(coveredFraction(0.1, 0.1, 0.2), 1.0);  // lip at the lower edge
  EXPECT_NEAR(coveredFraction(0.125, 0.1, 0.2), 0.75, 1e-15);
  EXPECT_NEAR(coveredFraction(0.19, 0.1, 0.2), 0.1, 1e-14);
  EXPECT_EQ(coveredFraction(0.2, 0.1, 0.2), 0.0);  // lip at the upper edge
  EXPECT_EQ(coveredFraction(0.5, 0.1, 0.2), 0.0);  // lip above: open
  EXPECT_EQ(coveredFraction(-1e30, 0.1, 0.2), 1.0);
  EXPECT_EQ(coveredFraction(kGateRemovedLipHeight, 0.1, 0.2), 0.0);
  // Either order of the span.
  EXPECT_NEAR(coveredFraction(0.125, 0.2, 0.1), 0.75, 1e-15);
  // Degenerate span: a point is covered iff the lip is at or below it.
  EXPECT_EQ(coveredFraction(0.1, 0.1, 0.1), 1.0);
  EXPECT_EQ(coveredFraction(0.1000001, 0.1, 0.1), 0.0);
  EXPECT_TRUE(std::isnan(coveredFraction(NAN, 0.1, 0.2)));
}

TEST(GateCoverage, FollowsTheGateThroughACellColumn) {
  // Cells of 1 cm over 0.4 m: covered height summed over the faces equals 0.4 − lip.
  for (double t : {0.0, 0.005, 0.013, 0.02, 0.04}) {
    const double lip = gateLipHeight(kFastGate, t);
    double covered = 0.0;
    for (int k = 0; k < 40; ++k) covered += 0.01 * coveredFraction(lip, 0.01 * k, 0.01 * (k + 1));
    EXPECT_NEAR(covered, std::max(0.0, 0.4 - lip), 1e-12) << "t = " << t;
  }
}
