// Small parts of the driver: PETSc option splitting, stage pipeline, time schedule, phase
// properties, diagnostics on known fields.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <algorithm>

#include "granflow/core/diagnostics.hpp"
#include "granflow/core/field_set.hpp"
#include "granflow/core/stage_pipeline.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/sim/time_schedule.hpp"
#include "granflow/util/petsc_options.hpp"

using namespace granflow;

TEST(PetscOptions, SplitsNamesAndValuesIncludingNegativeNumbers) {
  const auto options = splitPetscOptions("-ksp_type cg -ksp_monitor  -shift -1e-3 -x .5");
  ASSERT_EQ(options.size(), 4u);
  EXPECT_EQ(options[0], std::make_pair(std::string("-ksp_type"), std::string("cg")));
  EXPECT_EQ(options[1], std::make_pair(std::string("-ksp_monitor"), std::string("")));
  EXPECT_EQ(options[2], std::make_pair(std::string("-shift"), std::string("-1e-3")));
  EXPECT_EQ(options[3], std::make_pair(std::string("-x"), std::string(".5")));
  EXPECT_THROW(splitPetscOptions("cg -ksp_type"), std::invalid_argument);
}

TEST(PetscOptions, CaseOptionsArePrefixedAndTheCommandLineWins) {
  PetscOptionsSetValue(nullptr, "-unittest_ksp_rtol", "1e-3");  // as if from the command line
  applyCaseSolverOptions({{"unittest", "-ksp_rtol 1e-9 -ksp_type gmres"}});
  char value[64];
  PetscBool set = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, "-unittest_ksp_rtol", value, sizeof value, &set);
  EXPECT_TRUE(set);
  EXPECT_STREQ(value, "1e-3");
  PetscOptionsGetString(nullptr, nullptr, "-unittest_ksp_type", value, sizeof value, &set);
  EXPECT_TRUE(set);
  EXPECT_STREQ(value, "gmres");
}

TEST(StagePipeline, RunsActionsInStageOrderThenInsertionOrder) {
  StagePipeline pipeline;
  std::string trace;
  pipeline.add("projection", "p", [&](const StepContext&) { trace += "P"; });
  pipeline.add("properties", "a", [&](const StepContext&) { trace += "a"; });
  pipeline.add("properties", "b", [&](const StepContext& c) { trace += c.step == 3 ? "b" : "?"; });
  pipeline.run({0.0, 0.1, 3});
  EXPECT_EQ(trace, "abP");
  EXPECT_THROW(pipeline.add("teleport", "x", [](const StepContext&) {}), std::invalid_argument);
  EXPECT_EQ(pipeline.describe().front(), "properties: a, b");
}

TEST(StagePipeline, OrdersActionsWithinAStageByTheirPosition) {
  StagePipeline pipeline;
  std::string trace;
  pipeline.add(
      "momentum", "late", [&](const StepContext&) { trace += "L"; }, 70);
  pipeline.add(
      "momentum", "early", [&](const StepContext&) { trace += "E"; }, 10);
  pipeline.add(
      "momentum", "middle", [&](const StepContext&) { trace += "M"; }, 40);
  pipeline.add(
      "momentum", "middle_too", [&](const StepContext&) { trace += "m"; }, 40);
  pipeline.run({0.0, 0.1, 1});
  EXPECT_EQ(trace, "EMmL");  // by position, ties in the order added
}

TEST(StagePipeline, RunsANestedPipelineAndListsItsActions) {
  StagePipeline inner({"first", "second"}, "unittest_inner_");
  std::string trace;
  inner.add("second", "b", [&](const StepContext&) { trace += "b"; });
  inner.add("first", "a", [&](const StepContext&) { trace += "a"; });
  EXPECT_THROW(inner.add("properties", "x", [](const StepContext&) {}), std::invalid_argument);
  StagePipeline outer;
  outer.add("properties", "p", [&](const StepContext&) { trace += "p"; });
  outer.addNested("post_step", "inner", inner);
  outer.run({0.0, 0.1, 1});
  EXPECT_EQ(trace, "pab");
  const std::vector<std::string> lines = outer.describe();
  EXPECT_NE(std::find(lines.begin(), lines.end(), "  inner > first: a"), lines.end());
  const std::vector<std::string> timings = outer.timings();
  ASSERT_EQ(timings.size(), 4u);  // p, inner and inner's two actions
  EXPECT_EQ(timings[2].rfind("post_step/inner > first/a: ", 0), 0u) << timings[2];
}

TEST(PhaseProperties, MixtureAndHarmonicMeans) {
  EXPECT_DOUBLE_EQ(mixtureDensity(0.25, 1000.0, 1.0), 250.75);
  EXPECT_DOUBLE_EQ(mixtureViscosity(1.0, 5.0, 1e-5), 5.0);
  EXPECT_DOUBLE_EQ(harmonicFaceViscosity(1e5, 1e-5), 2.0 * 1e5 * 1e-5 / (1e5 + 1e-5));
  EXPECT_EQ(harmonicFaceViscosity(0.0, 0.0), 0.0);
}

namespace {
// 2 × 1 m, 0.1 m cells: the diagnostics tests' tank.
GridSpec tankOf20By10Cells() {
  GridSpec spec;
  spec.extent = {2.0, 1.0, 1.0};
  spec.cells = {20, 10, 1};
  return spec;
}
}  // namespace

TEST(Diagnostics, FrontIsContinuousAsTheNextBedCellFills) {
  Grid grid(PETSC_COMM_WORLD, tankOf20By10Cells());
  Field gamma(grid, Location::cell(), "gamma");
  auto frontWithNextCell = [&](double fill) {  // full bed cells i < 5, cell 5 at `fill`
    {
      auto g = gamma.writeOwned();
      forEach(gamma.owned(), [&](int i, int j, int k) {
        g(i, j, k) = j > 0 ? 0.0 : (i < 5 ? 1.0 : (i == 5 ? fill : 0.0));
      });
    }
    gamma.updateGhosts();
    return frontPosition(gamma);
  };
  // Exact for a vertical face on a cell face (fill 0) and at a cell centre (fill 0.5).
  EXPECT_NEAR(frontWithNextCell(0.0), 0.5, 1e-14);
  EXPECT_NEAR(frontWithNextCell(0.5), 0.55, 1e-14);
  // Across the switch of the last cell of the run (cell 5 passing 0.5): no jump.
  EXPECT_NEAR(frontWithNextCell(0.5 + 1e-9), 0.55, 1e-9);
  EXPECT_NEAR(frontWithNextCell(0.5 - 1e-9), 0.55, 1e-9);
  // Monotone in the fill, and within 0.09 cells of the vertical face's x = 0.5 + fill Δx.
  double previous = 0.0;
  for (double fill = 0.0; fill <= 1.0; fill += 0.05) {
    const double front = frontWithNextCell(fill);
    EXPECT_GT(front, previous - 1e-14);
    EXPECT_LE(std::abs(front - (0.5 + 0.1 * fill)), 0.09 * 0.1) << "fill " << fill;
    previous = front;
  }
}

TEST(Diagnostics, VolumeFrontResidualHeightAndProfileOfAStep) {
  Grid grid(PETSC_COMM_WORLD, tankOf20By10Cells());
  Field gamma(grid, Location::cell(), "gamma");
  {
    // Full for x < 0.5 below z = 0.4, plus a partly filled bed cell at i = 5 (gamma 0.3).
    auto g = gamma.writeOwned();
    forEach(gamma.owned(), [&](int i, int j, int k) {
      g(i, j, k) = (i < 5 && j < 4) ? 1.0 : (i == 5 && j == 0 ? 0.3 : 0.0);
    });
  }
  gamma.updateGhosts();
  const double cell = 0.1 * 0.1;
  EXPECT_NEAR(heavyVolume(gamma), (20 + 0.3) * cell, 1e-14);
  // γ = 1 at x = 0.45, 0.3 at 0.55: 0.5 at 0.45 + 0.1 × 0.5/0.7.
  EXPECT_NEAR(frontPosition(gamma), 0.45 + 0.1 * 0.5 / 0.7, 1e-14);
  EXPECT_NEAR(residualHeight(gamma), 0.4, 1e-14);
  EXPECT_DOUBLE_EQ(fieldMax(gamma), 1.0);
  EXPECT_DOUBLE_EQ(fieldMin(gamma), 0.0);
  const std::vector<double> h = interfaceHeightProfile(gamma);
  ASSERT_EQ(h.size(), 20u);
  EXPECT_NEAR(h[0], 0.4, 1e-14);
  EXPECT_NEAR(h[5], 0.03, 1e-14);
  EXPECT_NEAR(h[19], 0.0, 1e-14);
}

// Issue 19, item 5: with time.end = 1e9 the old tolerance (1e-10 · end = 0.1 s) made every event
// within 0.1 s look reached, and the step to it exceeded max_dt 20-fold.
TEST(TimeSchedule, ToleranceScalesWithTheStepNotTheEndTime) {
  EXPECT_LT(timeTolerance(1e9, 0.005), 1e-5);                  // far below the step ...
  EXPECT_GT(timeTolerance(1e9, 0.005), 4 * 1.2e-7);            // ... above the ulp of t near 1e9
  EXPECT_DOUBLE_EQ(timeTolerance(0.4, 0.005), 1e-10 * 0.005);  // usual cases: 1e-10 max_dt
  EXPECT_GT(timeTolerance(1e15, 0.005), 0.125);  // the ulp of 1e15: times stay distinguishable
}

TEST(TimeSchedule, AStepNeverExceedsItsBoundByMoreThanRoundOff) {
  const double max_dt = 0.005;
  // Far from the event: the bound.
  EXPECT_EQ(stepTowards(0.0, 1e9, max_dt), max_dt);
  EXPECT_EQ(stepTowards(0.1, 0.2, max_dt), max_dt);
  // Within reach: the whole way, shortened.
  EXPECT_EQ(stepTowards(0.198, 0.2, max_dt), 0.2 - 0.198);
  // Times summed in steps of the bound land on the event instead of leaving a sliver.
  double t = 0.0;
  for (int i = 0; i < 39; ++i) t += max_dt;
  const double last = stepTowards(t, 0.2, max_dt);
  EXPECT_EQ(t + last, 0.2);
  EXPECT_LE(last, max_dt * (1 + 1e-12));
  // But never more than that: 1e-9 beyond the bound is a step of the bound.
  EXPECT_EQ(stepTowards(0.0, max_dt * (1 + 1e-9), max_dt), max_dt);
}

TEST(FieldSet, ANamespaceStoresItsFieldsInTheParentSet) {
  Grid grid(PETSC_COMM_WORLD, tankOf20By10Cells());
  FieldSet fields(grid);
  FieldSet water(fields, "water_", {{"gamma", "water_gamma"}, {"pressure", "pore_pressure"}});
  Field& gamma = water.add("gamma", Location::cell());
  water.add("density", Location::cell());
  EXPECT_EQ(&fields.get("water_gamma"), &gamma);  // one field, two names: no copies
  EXPECT_TRUE(fields.has("water_density"));
  EXPECT_FALSE(fields.has("gamma"));
  EXPECT_EQ(water.storedName("pressure"), "pore_pressure");
  EXPECT_THROW(fields.add("water_gamma", Location::cell()), std::logic_error);
  EXPECT_THROW(water.get("pressure"), std::out_of_range);
}
