// Case overrides (--set KEY=VALUE, the Python Case): the edit lands on the key, keeps the rest of
// the text, adds missing keys in their section, and refuses what it cannot do with a CaseError
// naming the key. Every shipped case still parses after an override of a key it has.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "granflow/case/case_overrides.hpp"
#include "granflow/case/case_parser.hpp"

namespace granflow {
namespace {

const std::string kCase = R"(# a comment
name: minimal
grid:
  extent: [2.0, 1.0]   # metres
  cells: [20, 10]
time:
  end: 0.5
  cfl: 0.4
materials:
  water: {density: 1000, viscosity: 1.0e-3}
initial:
  regions:
    - {type: box, material: water, min: [0, 0], max: [0.5, 0.5]}
    - type: box
      material: water
      min: [1, 0]
      max: [1.5, 0.2]
physics:
output:
  monitors:
    - volume
    - kinetic_energy
)";

std::string set(const std::string& text, const std::string& key, const std::string& value) {
  return applyOverride(text, CaseOverride{key, value}, "case.yaml");
}

TEST(CaseOverrides, ReplacesAScalarInPlaceKeepingComments) {
  const std::string edited = set(kCase, "time.end", "2");
  EXPECT_NE(edited.find("  end: 2\n"), std::string::npos);
  EXPECT_NE(edited.find("# a comment"), std::string::npos);
  EXPECT_NE(edited.find("[2.0, 1.0]   # metres"), std::string::npos);
  EXPECT_EQ(edited.size(), kCase.size() - 2);  // "0.5" became "2"
  EXPECT_DOUBLE_EQ(parseCase(edited).time.end, 2.0);
}

TEST(CaseOverrides, ReplacesAFlowListAndAnEntryOfAFlowMap) {
  const std::string cells = set(kCase, "grid.cells", "[40, 30]");
  EXPECT_EQ(parseCase(cells).grid.cells[1], 30);
  const std::string one = set(kCase, "grid.cells[0]", "64");
  EXPECT_EQ(parseCase(one).grid.cells[0], 64);
  EXPECT_EQ(parseCase(one).grid.cells[1], 10);
  const std::string viscosity = set(kCase, "materials.water.viscosity", "2.5e-3");
  EXPECT_NE(viscosity.find("{density: 1000, viscosity: 2.5e-3}"), std::string::npos);
  const std::string density = set(kCase, "materials.water.density", "998");
  EXPECT_NE(density.find("{density: 998, viscosity: 1.0e-3}"), std::string::npos);
}

TEST(CaseOverrides, EditsListElementsInFlowAndBlockStyle) {
  const std::string flow = set(kCase, "initial.regions[0].max", "[0.25, 0.5]");
  EXPECT_NE(flow.find("max: [0.25, 0.5]}"), std::string::npos);
  const std::string block = set(kCase, "initial.regions[1].max", "[1.25, 0.1]");
  EXPECT_NE(block.find("      max: [1.25, 0.1]\n"), std::string::npos);
  EXPECT_NO_THROW(parseCase(block));
}

TEST(CaseOverrides, ReplacesABlockListByAFlowOne) {
  const std::string edited = set(kCase, "output.monitors", "[volume]");
  EXPECT_NE(edited.find("  monitors: [volume]\n"), std::string::npos);
  EXPECT_EQ(edited.find("kinetic_energy"), std::string::npos);
  EXPECT_EQ(edited.find("physics:\noutput:\n"), edited.find("physics:"));
}

TEST(CaseOverrides, AddsMissingKeysToTheEndOfTheirSection) {
  const std::string max_dt = set(kCase, "time.max_dt", "0.01");
  EXPECT_NE(max_dt.find("  cfl: 0.4\n  max_dt: 0.01\nmaterials:"), std::string::npos);
  EXPECT_DOUBLE_EQ(parseCase(max_dt).time.max_dt, 0.01);
  // Into an empty section, into a flow map, and a new section at the end.
  const std::string gravity = set(kCase, "physics.gravity", "[0, -9.8]");
  EXPECT_NE(gravity.find("physics:\n  gravity: [0, -9.8]\noutput:"), std::string::npos);
  const std::string model = set(kCase, "materials.water.model", "newtonian");
  EXPECT_NE(model.find("water: {model: newtonian, density"), std::string::npos);
  const std::string section = set(kCase, "solver.type", "two_phase");
  EXPECT_NE(section.find("    - kinetic_energy\nsolver:\n  type: two_phase\n"), std::string::npos);
  // Into a block list element's map.
  const std::string height = set(kCase, "initial.regions[1].name", "pool");
  EXPECT_NE(height.find("      max: [1.5, 0.2]\n      name: pool\n"), std::string::npos);
}

TEST(CaseOverrides, OverridesApplyInOrder) {
  const std::string text = applyOverrides(kCase, {{"time.end", "1"}, {"time.end", "3"}}, "f.yaml");
  EXPECT_DOUBLE_EQ(parseCase(text).time.end, 3.0);
}

TEST(CaseOverrides, RefusalsNameTheKey) {
  const auto refusal = [](const std::string& key, const std::string& value) {
    try {
      set(kCase, key, value);
    } catch (const CaseError& error) {
      EXPECT_EQ(error.key(), key);
      EXPECT_EQ(error.file(), "case.yaml");
      return error.problem();
    }
    return std::string("no error");
  };
  EXPECT_NE(refusal("time..end", "1").find("not a key path"), std::string::npos);
  EXPECT_NE(refusal("time.end", "[1, 2").find("not one YAML value"), std::string::npos);
  EXPECT_NE(refusal("time.end.value", "1").find("time.end is a value, not a section"),
            std::string::npos);
  EXPECT_NE(refusal("grid.cells[2]", "5").find("does not add them"), std::string::npos);
  EXPECT_NE(refusal("grid.cells.x", "5").find("grid.cells is a list"), std::string::npos);
}

TEST(CaseOverrides, AnUnknownKeyIsRefusedByTheParserAtItsLine) {
  const std::string edited = set(kCase, "time.ned", "2");
  try {
    parseCase(edited, "case.yaml");
    FAIL() << "an unknown key was accepted";
  } catch (const CaseError& error) {
    EXPECT_EQ(error.key(), "time.ned");
    EXPECT_EQ(error.line(), 9);  // appended after "cfl: 0.4", line 8
  }
}

TEST(CaseOverrides, ParsesAssignments) {
  const CaseOverride parsed = parseOverride(" materials.grains.mu_s = 0.4 ");
  EXPECT_EQ(parsed.key, "materials.grains.mu_s");
  EXPECT_EQ(parsed.value, "0.4");
  EXPECT_EQ(parseOverride("a=b=c").value, "b=c");
  EXPECT_THROW(parseOverride("time.end"), std::invalid_argument);
  EXPECT_THROW(parseOverride("=1"), std::invalid_argument);
  EXPECT_THROW(parseOverride("time.end="), std::invalid_argument);
}

// Every shipped case takes two overrides, whatever the layout of its file: time.end replaced by
// its own value (so that output times and series still cover the run) and time.cfl replaced or
// added. The edited case parses to the same settings but the CFL number.
TEST(CaseOverrides, EveryShippedCaseTakesAnOverride) {
  int cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(GRANFLOW_SOURCE_DIR "/cases")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string path = entry.path().string();
    const std::string text = readCaseText(path);
    const CaseConfig before = parseCase(text, path);
    char end[40];
    std::snprintf(end, sizeof end, "%.17g", before.time.end);
    const std::string edited = set(set(text, "time.end", end), "time.cfl", "0.3125");
    const CaseConfig after = parseCase(edited, path);
    EXPECT_EQ(after.time.end, before.time.end) << path;
    EXPECT_EQ(after.time.cfl, 0.3125) << path;
    EXPECT_EQ(after.grid.cells, before.grid.cells) << path;
    EXPECT_EQ(after.output.monitors, before.output.monitors) << path;
    ++cases;
  }
  EXPECT_GT(cases, 30);
}

}  // namespace
}  // namespace granflow
