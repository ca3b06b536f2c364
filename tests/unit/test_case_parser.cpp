// Case-file parser: good cases give the expected values and defaults, every shipped case loads,
// and every file in tests/data/broken fails with the message and line its header announces.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "granflow/case/case_parser.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

const std::string kDataDir = GRANFLOW_TEST_DATA_DIR;

// The smallest valid case; tests append sections to it.
const std::string kMinimal2d = R"(name: minimal
grid:
  extent: [2.0, 1.0]
  cells: [20, 10]
time:
  end: 0.5
)";

std::vector<fs::path> yamlFilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The CaseError parseCase throws for `text`; fails the test if it does not throw one.
CaseError errorFor(const std::string& text) {
  try {
    parseCase(text, "inline.yaml");
  } catch (const CaseError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a CaseError for:\n" << text;
  return CaseError("", 0, "", "");
}

TEST(CaseParser, ZalesakDiskFile) {
  const CaseConfig c = loadCase(kDataDir + "/good/zalesak_disk.yaml");
  EXPECT_EQ(c.name, "zalesak_disk");
  EXPECT_EQ(c.description, "Slotted disk, one full revolution");
  EXPECT_EQ(c.source_path, kDataDir + "/good/zalesak_disk.yaml");
  EXPECT_EQ(c.grid.dimension, 2);
  EXPECT_EQ(c.grid.cells, (std::array<int, 3>{100, 100, 1}));
  EXPECT_DOUBLE_EQ(c.grid.extent[1], 1.0);
  EXPECT_DOUBLE_EQ(c.time.cfl, 0.4);
  EXPECT_DOUBLE_EQ(c.time.max_dt, 0.01);
  ASSERT_TRUE(c.time.initial_dt.has_value());
  EXPECT_DOUBLE_EQ(*c.time.initial_dt, 1e-4);
  EXPECT_DOUBLE_EQ(c.physics.gravity[1], -9.81);
  EXPECT_EQ(c.physics.heavy_material, "water");
  EXPECT_EQ(c.physics.light_material, "air");

  ASSERT_EQ(c.materials.size(), 2u);
  const MaterialConfig& water = c.materials.at("water");
  EXPECT_EQ(water.name, "water");
  EXPECT_EQ(water.model_name, "newtonian");
  EXPECT_DOUBLE_EQ(water.density, 1000.0);
  EXPECT_DOUBLE_EQ(water.viscosity, 1e-3);
  EXPECT_DOUBLE_EQ(c.materials.at("air").viscosity, 1.8e-5);

  ASSERT_EQ(c.regions.size(), 2u);
  EXPECT_EQ(c.regions[0].kind, RegionConfig::Kind::Disk);
  EXPECT_DOUBLE_EQ(c.regions[0].centre[1], 0.75);
  EXPECT_DOUBLE_EQ(c.regions[0].radius, 0.15);
  EXPECT_EQ(c.regions[0].line, 21);
  EXPECT_EQ(c.regions[1].kind, RegionConfig::Kind::Box);
  EXPECT_EQ(c.regions[1].material, "air");
  EXPECT_DOUBLE_EQ(c.regions[1].max[1], 0.85);

  EXPECT_EQ(c.boundaries[kSideXMin].kind, BoundaryKind::NoSlipWall);
  EXPECT_EQ(c.boundaries[kSideXMax].kind, BoundaryKind::FreeSlipWall);
  EXPECT_EQ(c.boundaries[sideOf(1, false, 2)].kind, BoundaryKind::NoSlipWall);
  EXPECT_EQ(c.boundaries[sideOf(1, true, 2)].kind, BoundaryKind::Open);

  EXPECT_EQ(c.output.fields, (std::vector<std::string>{"gamma", "velocity"}));
  EXPECT_EQ(c.output.monitors, (std::vector<std::string>{"volume", "gamma_min", "gamma_max"}));
  EXPECT_EQ(c.output.profile_times, (std::vector<double>{0.25, 0.5, 0.75}));
  EXPECT_DOUBLE_EQ(c.output.field_interval, 0.05);
  EXPECT_DOUBLE_EQ(c.output.checkpoint_interval, 0.5);
  EXPECT_EQ(c.output.checkpoint_keep, 2);

  EXPECT_EQ(c.solver.type, SolverType::Advection);
  EXPECT_EQ(c.solver.advection_scheme, AdvectionScheme::Plic);
  EXPECT_EQ(c.solver.velocity.kind, PrescribedVelocityConfig::Kind::Rotation);
  EXPECT_DOUBLE_EQ(c.solver.velocity.centre[0], 0.5);
  EXPECT_NEAR(c.solver.velocity.angular_velocity, 6.283185307, 1e-9);
  EXPECT_EQ(c.solver_options.at("vof"), "-ksp_type cg -pc_type jacobi");
}

TEST(CaseParser, GravityWaveCfl) {
  EXPECT_FALSE(parseCase(kMinimal2d, "inline.yaml").time.gravity_wave_cfl.has_value());
  const CaseConfig c = parseCase(kMinimal2d + "  gravity_wave_cfl: 1.25\n", "inline.yaml");
  ASSERT_TRUE(c.time.gravity_wave_cfl.has_value());
  EXPECT_DOUBLE_EQ(*c.time.gravity_wave_cfl, 1.25);
  EXPECT_EQ(errorFor(kMinimal2d + "  gravity_wave_cfl: 0\n").key(), "time.gravity_wave_cfl");
}

TEST(CaseParser, PressureTolerance) {
  const std::string two_phase = kMinimal2d +
                                "materials: {water: {density: 1000, viscosity: 1e-3}, air: "
                                "{density: 1}}\nphysics: {heavy_material: water}\n"
                                "solver: {type: two_phase";
  EXPECT_DOUBLE_EQ(parseCase(two_phase + "}\n", "d.yaml").solver.pressure_tolerance, 1e-10);
  EXPECT_DOUBLE_EQ(
      parseCase(two_phase + ", pressure_tolerance: 1.0e-12}\n", "t.yaml").solver.pressure_tolerance,
      1e-12);
  EXPECT_EQ(errorFor(two_phase + ", pressure_tolerance: 0}\n").key(), "solver.pressure_tolerance");
}

TEST(CaseParser, PressureSplittingDefault) {
  const std::string two_phase = kMinimal2d + "solver: {type: two_phase}\n";
  const std::string water =
      "materials: {water: {density: 1000, viscosity: 1e-3}, air: {density: 1}}\n";
  const std::string sand =
      "materials: {sand: {model: constant_friction, density: 1500, friction_angle_deg: 30}, "
      "air: {density: 1}}\nphysics: {heavy_material: sand}\n";
  EXPECT_EQ(parseCase(two_phase + water + "physics: {heavy_material: water}\n", "w.yaml")
                .solver.pressure_splitting,
            PressureSplitting::Standard);
  EXPECT_EQ(parseCase(two_phase + sand, "s.yaml").solver.pressure_splitting,
            PressureSplitting::Projected);
  EXPECT_EQ(
      parseCase(kMinimal2d + "solver: {type: two_phase, pressure_splitting: standard}\n" + sand,
                "s.yaml")
          .solver.pressure_splitting,
      PressureSplitting::Standard);
}

TEST(CaseParser, DamBreak3dFile) {
  const CaseConfig c = loadCase(kDataDir + "/good/dam_break_3d.yaml");
  EXPECT_EQ(c.grid.dimension, 3);
  EXPECT_EQ(c.grid.cells, (std::array<int, 3>{40, 8, 20}));
  EXPECT_DOUBLE_EQ(c.grid.origin[0], -0.5);
  EXPECT_DOUBLE_EQ(c.grid.extent[2], 0.5);
  EXPECT_DOUBLE_EQ(c.time.max_dt, 0.2);  // default end / 10
  EXPECT_FALSE(c.time.initial_dt.has_value());
  // slope_deg: 30 tilts gravity in the x-z plane.
  EXPECT_NEAR(c.physics.gravity[0], 9.81 * 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(c.physics.gravity[1], 0.0);
  EXPECT_NEAR(c.physics.gravity[2], -9.81 * std::sqrt(3.0) / 2.0, 1e-12);

  ASSERT_EQ(c.regions.size(), 3u);
  EXPECT_DOUBLE_EQ(c.regions[0].max[2], 0.4);
  EXPECT_EQ(c.regions[0].line, 17);
  EXPECT_EQ(c.regions[1].kind, RegionConfig::Kind::Disk);
  EXPECT_DOUBLE_EQ(c.regions[1].centre[2], 0.1);
  EXPECT_EQ(c.regions[2].kind, RegionConfig::Kind::Height);
  ASSERT_EQ(c.regions[2].points.size(), 2u);
  EXPECT_DOUBLE_EQ(c.regions[2].points[1][1], 0.1);

  EXPECT_EQ(c.boundaries[kSideYMin].kind, BoundaryKind::Periodic);
  EXPECT_EQ(c.boundaries[kSideYMax].kind, BoundaryKind::Periodic);
  EXPECT_EQ(c.boundaries[kSideZMax].kind, BoundaryKind::Open);
  EXPECT_EQ(c.boundaries[kSideXMin].kind, BoundaryKind::NoSlipWall);
  EXPECT_EQ(c.solver.velocity.kind, PrescribedVelocityConfig::Kind::Uniform);
  EXPECT_DOUBLE_EQ(c.solver.velocity.velocity[0], 1.0);
  EXPECT_DOUBLE_EQ(c.materials.at("air").viscosity, 0.0);
}

TEST(CaseParser, DefaultsFor2d) {
  const CaseConfig c = parseCase(kMinimal2d);
  EXPECT_EQ(c.source_path, "<string>");
  EXPECT_EQ(c.description, "");
  EXPECT_EQ(c.grid.dimension, 2);
  EXPECT_EQ(c.grid.origin, (Vec3{0.0, 0.0, 0.0}));
  EXPECT_EQ(c.grid.extent, (Vec3{2.0, 1.0, 1.0}));
  EXPECT_EQ(c.grid.cells, (std::array<int, 3>{20, 10, 1}));
  EXPECT_DOUBLE_EQ(c.time.cfl, 0.5);
  EXPECT_DOUBLE_EQ(c.time.max_dt, 0.05);
  EXPECT_FALSE(c.time.initial_dt.has_value());
  EXPECT_EQ(c.physics.gravity, (Vec3{0.0, -9.81, 0.0}));
  EXPECT_EQ(c.physics.heavy_material, "");
  EXPECT_EQ(c.physics.light_material, "");
  EXPECT_TRUE(c.materials.empty());
  EXPECT_TRUE(c.regions.empty());
  for (const auto& side : c.boundaries) EXPECT_EQ(side.kind, BoundaryKind::NoSlipWall);
  EXPECT_EQ(c.output.fields, (std::vector<std::string>{"gamma"}));
  EXPECT_EQ(c.output.monitors, (std::vector<std::string>{"volume"}));
  EXPECT_DOUBLE_EQ(c.output.field_interval, 0.0);
  EXPECT_DOUBLE_EQ(c.output.monitor_interval, 0.0);
  EXPECT_DOUBLE_EQ(c.output.checkpoint_interval, 0.0);
  EXPECT_EQ(c.output.checkpoint_keep, 3);
  EXPECT_TRUE(c.output.profile_times.empty());
  EXPECT_EQ(c.solver.type, SolverType::Advection);
  EXPECT_EQ(c.solver.advection_scheme, AdvectionScheme::Upwind);
  EXPECT_EQ(c.solver.velocity.kind, PrescribedVelocityConfig::Kind::Uniform);
  EXPECT_EQ(c.solver.velocity.velocity, (Vec3{0.0, 0.0, 0.0}));
  EXPECT_TRUE(c.solver_options.empty());
}

TEST(CaseParser, DefaultsFor3d) {
  const CaseConfig c = parseCase(R"(name: cube
grid: {dimension: 3, extent: [1, 2, 3], cells: [4, 5, 6]}
time: {end: 1}
physics:
boundaries: {y_max: free_slip}
)");
  EXPECT_EQ(c.grid.cells, (std::array<int, 3>{4, 5, 6}));
  EXPECT_EQ(c.physics.gravity, (Vec3{0.0, 0.0, -9.81}));
  EXPECT_EQ(c.boundaries[kSideYMax].kind, BoundaryKind::FreeSlipWall);
  EXPECT_EQ(c.boundaries[sideOf(2, true, 3)].kind, BoundaryKind::NoSlipWall);
}

TEST(CaseParser, EveryGoodFileLoads) {
  const auto files = yamlFilesIn(kDataDir + "/good");
  EXPECT_GE(files.size(), 3u);
  for (const auto& file : files) EXPECT_NO_THROW(loadCase(file.string())) << file;
}

TEST(CaseParser, EveryShippedCaseLoads) {
  const auto files = yamlFilesIn(fs::path(GRANFLOW_SOURCE_DIR) / "cases");
  EXPECT_FALSE(files.empty()) << "no cases/*.yaml found";
  for (const auto& file : files) {
    try {
      loadCase(file.string());
    } catch (const CaseError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(CaseParser, MaterialDefaultsAndRegionTypes) {
  const CaseConfig c = parseCase(kMinimal2d + R"(materials:
  sand: {density: 2500}
  air: {density: 1.2}
initial:
  regions:
    - {type: polygon, material: sand, points: [[0, 0], [2, 0], [0, 1]]}
    - {type: height, material: air, profile: [[0.5, 0.25]]}
)");
  EXPECT_EQ(c.physics.heavy_material, "sand");  // first region's material
  EXPECT_EQ(c.physics.light_material, "air");
  EXPECT_EQ(c.regions[0].kind, RegionConfig::Kind::Polygon);
  EXPECT_EQ(c.regions[0].points.size(), 3u);
  EXPECT_EQ(c.regions[0].line, 12);
  EXPECT_EQ(c.regions[1].line, 13);
  EXPECT_EQ(c.regions[1].points[0], (std::array<double, 2>{0.5, 0.25}));
  EXPECT_TRUE(c.materials.at("sand").newtonian());
}

TEST(CaseParser, PrescribedVelocities) {
  const CaseConfig vortex = parseCase(kMinimal2d +
                                      "solver: {velocity: {type: single_vortex, "
                                      "period: 8}}\n");
  EXPECT_EQ(vortex.solver.velocity.kind, PrescribedVelocityConfig::Kind::SingleVortex);
  EXPECT_DOUBLE_EQ(vortex.solver.velocity.period, 8.0);
  EXPECT_NE(errorFor(kMinimal2d + "solver: {velocity: {type: single_vortex, period: 0}}\n")
                .key()
                .find("solver.velocity.period"),
            std::string::npos);
  EXPECT_NE(
      std::string(errorFor(kMinimal2d + "solver: {velocity: {type: rotation, period: 1}}\n").what())
          .find("unknown key (allowed: type, centre, angular_velocity)"),
      std::string::npos);
}

TEST(CaseParser, NumbersAndIntegers) {
  // Integers written with an exponent are fine as long as they are integral.
  EXPECT_EQ(parseCase("name: a\ngrid: {extent: [1, 1], cells: [1e2, 50]}\ntime: {end: 1}\n")
                .grid.cells[0],
            100);
  for (const char* bad :
       {".inf", "-.inf", ".NaN", "nan", "1e400", "-1e16", "0x10", "'1.5x'", "[1]"}) {
    const CaseError e = errorFor(
        std::string("name: a\ngrid: {extent: [1, 1], cells: [1, 1]}\ntime: {end: ") + bad + "}\n");
    EXPECT_EQ(e.key(), "time.end") << bad;
    EXPECT_EQ(e.line(), 3) << bad;
  }
  EXPECT_NE(errorFor(kMinimal2d + "output: {checkpoint_keep: 2147483648}\n")
                .problem()
                .find("out of range"),
            std::string::npos);
  EXPECT_NE(errorFor(kMinimal2d + "output: {checkpoint_keep: 1.5}\n")
                .problem()
                .find("expected an integer"),
            std::string::npos);
}

TEST(CaseParser, RegionBoundsAllowRoundOff) {
  const std::string head =
      kMinimal2d + "materials: {water: {density: 1000}}\ninitial:\n  regions:\n";
  EXPECT_NO_THROW(parseCase(head + "    - {type: box, material: water, min: [0, 0], max: [2, "
                                   "1.0000000000001]}\n"));
  EXPECT_NE(std::string(errorFor(head + "    - {type: box, material: water, min: [0, 0], max: "
                                        "[2, 1.001]}\n")
                            .what())
                .find("partly outside the domain"),
            std::string::npos);
  EXPECT_NE(errorFor(head + "    - {type: box, material: water, min: [0.5, 0], max: [0.5, 1]}\n")
                .problem()
                .find("max must be greater than min along x"),
            std::string::npos);
}

TEST(CaseParser, ErrorMessageFormat) {
  const CaseError e = errorFor(kMinimal2d + "boundaries:\n  z_max: wet\n");
  EXPECT_EQ(e.file(), "inline.yaml");
  EXPECT_EQ(e.line(), 8);
  EXPECT_EQ(e.key(), "boundaries.z_max");
  EXPECT_EQ(e.problem(),
            "unknown value 'wet' (allowed: no_slip, free_slip, open, periodic, coulomb_slip)");
  EXPECT_STREQ(e.what(),
               "inline.yaml:8: boundaries.z_max: unknown value 'wet' (allowed: no_slip, "
               "free_slip, open, periodic, coulomb_slip)");
}

TEST(CaseParser, WholeFileErrors) {
  try {
    loadCase(kDataDir + "/no_such_case.yaml");
    FAIL() << "expected a CaseError";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_case.yaml:0: cannot open"), std::string::npos);
  }
  EXPECT_NE(std::string(errorFor("just text").what()).find("expected a map"), std::string::npos);
  EXPECT_NE(std::string(errorFor(kMinimal2d + "---\nname: b\n").what()).find("one YAML document"),
            std::string::npos);
  EXPECT_NE(std::string(errorFor("# only a comment\n").what()).find("empty"), std::string::npos);
  // yaml-cpp 0.7's LoadAll loops forever, allocating, on these (jbeder/yaml-cpp#1040).
  for (const char* stuck : {",", "\"a\"\n,", "- &x\n,", "name: a\n---\n,"})
    EXPECT_NE(errorFor(stuck).problem().find("YAML"), std::string::npos) << stuck;
}

// The header of a broken case: "# expect: <substring>" and optionally "# expect-line: <n>".
struct Expectation {
  std::string substring;
  int line = -1;
};

Expectation readExpectation(const fs::path& file) {
  std::ifstream in(file);
  Expectation expectation;
  std::string text;
  for (int i = 0; i < 2 && std::getline(in, text); ++i) {
    if (text.rfind("# expect: ", 0) == 0) expectation.substring = text.substr(10);
    if (text.rfind("# expect-line: ", 0) == 0) expectation.line = std::stoi(text.substr(15));
  }
  return expectation;
}

TEST(CaseParser, BrokenCasesFailAsAnnounced) {
  const auto files = yamlFilesIn(kDataDir + "/broken");
  EXPECT_GE(files.size(), 20u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    const Expectation expectation = readExpectation(file);
    ASSERT_FALSE(expectation.substring.empty()) << "first line must be '# expect: ...'";
    try {
      loadCase(file.string());
      ADD_FAILURE() << "loaded without error";
    } catch (const CaseError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(expectation.substring), std::string::npos) << message;
      EXPECT_EQ(message.rfind(file.string() + ":", 0), 0u) << message;
      if (expectation.line >= 0) {
        EXPECT_EQ(e.line(), expectation.line) << message;
        EXPECT_NE(message.find(":" + std::to_string(expectation.line) + ": "), std::string::npos);
      }
    }
  }
}

TEST(CaseParser, GranularMaterialParametersAreRead) {
  const CaseConfig config = parseCase(R"(name: beads
grid: {extent: [1.0, 1.0], cells: [10, 10]}
time: {end: 1.0}
materials:
  beads: {model: mu_of_i, density: 1550, mu_s: 0.48, mu_2: 0.73, I0: 0.279,
          grain_diameter: 0.7e-3, grain_density: 2500}
  sand: {model: constant_friction, density: 1259.6, friction_angle_deg: 33}
)");
  const MaterialConfig& beads = config.materials.at("beads");
  EXPECT_EQ(beads.model_name, "mu_of_i");
  EXPECT_DOUBLE_EQ(beads.density, 1550.0);
  ASSERT_TRUE(beads.rheology.has_value());
  EXPECT_DOUBLE_EQ(std::get<MuOfI>(*beads.rheology).mu_2, 0.73);
  EXPECT_DOUBLE_EQ(std::get<MuOfI>(*beads.rheology).grain_diameter, 0.7e-3);
  EXPECT_DOUBLE_EQ(
      std::get<ConstantFriction>(*config.materials.at("sand").rheology).friction_coefficient,
      frictionCoefficientFromAngleDegrees(33.0));
}

TEST(CaseParser, CoulombSlipBoundary) {
  const CaseConfig config = parseCase(
      kMinimal2d +
          "materials: {sand: {model: constant_friction, density: 1500, "
          "friction_angle_deg: 30}, air: {density: 1.0}}\n"
          "initial: {regions: [{type: box, material: sand, min: [0, 0], max: [1, 0.5]}]}\n"
          "boundaries:\n  z_min: {type: coulomb_slip, friction_coefficient: 0.4}\n"
          "solver: {type: two_phase}\n",
      "inline.yaml");
  ASSERT_TRUE(config.boundaries[kSideZMin].friction_coefficient.has_value());
  EXPECT_EQ(*config.boundaries[kSideZMin].friction_coefficient, 0.4);
  EXPECT_EQ(config.boundaries[kSideZMin].kind, BoundaryKind::NoSlipWall);
  EXPECT_FALSE(config.boundaries[kSideZMax].friction_coefficient.has_value());
  const CaseError bare = errorFor(kMinimal2d + "boundaries:\n  z_min: coulomb_slip\n");
  EXPECT_EQ(bare.key(), "boundaries.z_min");
  EXPECT_NE(bare.problem().find("friction_coefficient"), std::string::npos);
  const CaseError negative = errorFor(
      kMinimal2d + "boundaries:\n  z_min: {type: coulomb_slip, friction_coefficient: -1}\n");
  EXPECT_EQ(negative.key(), "boundaries.z_min.friction_coefficient");
  const CaseError advection = errorFor(
      kMinimal2d + "boundaries:\n  z_min: {type: coulomb_slip, friction_coefficient: 0.4}\n");
  EXPECT_EQ(advection.problem(), "coulomb_slip needs solver.type two_phase or coupled_mixture");
}

// ---------------------------------------------------------------------------------------------
// Issue 19: line numbers for every key, bounded one-line messages, CR line ends, gravity.

TEST(CaseParser, LineOfEveryKeyAndItsNearestParent) {
  const CaseConfig c = parseCase(kMinimal2d +        // lines 1-6
                                     "materials:\n"  // 7
                                     "  grains: {model: constant_friction, density: 1500,\n"  // 8
                                     "           friction_angle_deg: 30}\n"                   // 9
                                     "output:\n"                                              // 10
                                     "  monitor_interval: 0.1\n"                              // 11
                                     "  fields: [gamma,\n"                                    // 12
                                     "           velocity]\n"                                 // 13
                                     "solver_options:\n"                                      // 14
                                     "  ns: -ksp_type cg\n",                                  // 15
                                 "inline.yaml");
  const std::pair<const char*, int> expected[] = {
      {"name", 1},
      {"grid.cells", 4},
      {"time.end", 6},
      {"materials.grains", 8},
      {"materials.grains.friction_angle_deg", 9},
      {"output.fields", 12},
      {"output.fields[1]", 13},
      {"solver_options.ns", 15},
      // Keys the file does not have: their nearest parent's line.
      {"materials.grains.mu_s", 8},
      {"output.checkpoint_keep", 10},
      {"grid.cells[7]", 4},
      // Nothing known: line 1 of a parsed case.
      {"solver", 1},
      {"", 1}};
  for (const auto& [key, line] : expected) EXPECT_EQ(c.lineOf(key), line) << key;
  // A case built in code has no lines at all.
  CaseConfig in_code = c;
  in_code.source_path.clear();
  in_code.key_lines.clear();
  EXPECT_EQ(in_code.lineOf("grid.cells"), 0);
}

TEST(CaseParser, LineOfShippedCaseKeys) {
  const CaseConfig c = loadCase(kDataDir + "/good/zalesak_disk.yaml");
  EXPECT_EQ(c.lineOf("initial.regions[0]"), c.regions[0].line);
  EXPECT_EQ(c.lineOf("initial.regions[1]"), c.regions[1].line);
  for (const auto& [key, line] : c.key_lines) EXPECT_GT(line, 0) << key;
  EXPECT_GT(c.key_lines.size(), 20u);
}

// Every message is one line of at most 300 characters: the file and line, a key, the problem.
void expectOneShortLine(const CaseError& e) {
  const std::string message = e.what();
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message.find('\r'), std::string::npos) << message;
  EXPECT_EQ(message.find('\0'), std::string::npos);
  EXPECT_LE(message.size(), 300u) << message;
  EXPECT_GT(e.line(), 0) << message;
  EXPECT_FALSE(e.key().empty()) << message;
}

TEST(CaseParser, LongKeysAreCutInMessages) {
  // yaml-cpp refuses keys over 1024 characters as a syntax error, shorter ones are unknown keys.
  for (const std::size_t length : {std::size_t{1000}, std::size_t{200000}}) {
    const CaseError e = errorFor(kMinimal2d + std::string(length, 'k') + ": 1\n");
    SCOPED_TRACE(length);
    expectOneShortLine(e);
    EXPECT_EQ(e.line(), 7);
    const std::string cut =
        std::string(80, 'k') + "... (" + std::to_string(length) + " characters)";
    EXPECT_NE(std::string(e.what()).find("inline.yaml:7: " + cut + ": "), std::string::npos)
        << e.what();
  }
  const CaseError unknown = errorFor(kMinimal2d + std::string(1000, 'k') + ": 1\n");
  EXPECT_NE(std::string(unknown.what()).find("unknown key (allowed: name, description, grid"),
            std::string::npos)
      << unknown.what();
}

TEST(CaseParser, LongValuesAreCutInMessages) {
  const std::string value(200000, 'v');
  for (const std::string& text :
       {kMinimal2d + "boundaries: {z_max: " + value + "}\n",
        "name: " + value + "!\n" + kMinimal2d.substr(kMinimal2d.find('\n') + 1),
        kMinimal2d + "solver_options: {ns: " + value + "}\n",
        kMinimal2d + "output: {monitors: [" + value + "]}\n"}) {
    const CaseError e = errorFor(text);
    expectOneShortLine(e);
    EXPECT_NE(std::string(e.what()).find(std::string(40, 'v') + "... (200"), std::string::npos)
        << e.what();
  }
  // The allowed list stays after the cut value.
  const CaseError boundary = errorFor(kMinimal2d + "boundaries: {z_max: " + value + "}\n");
  EXPECT_NE(std::string(boundary.what()).find("(allowed: no_slip, free_slip, open, periodic"),
            std::string::npos);
}

TEST(CaseParser, ControlCharactersAreEscapedInMessages) {
  const CaseError key = errorFor(kMinimal2d + std::string("ab\x01z: 1\n"));
  expectOneShortLine(key);
  EXPECT_NE(std::string(key.what()).find("inline.yaml:7: ab\\x01z: unknown key"), std::string::npos)
      << key.what();
  const CaseError value =
      errorFor(kMinimal2d + std::string("boundaries: {z_max: \"we\\nt\\0\\x1b\"}\n"));
  expectOneShortLine(value);
  EXPECT_NE(std::string(value.what()).find("unknown value 'we\\nt\\0\\x1b'"), std::string::npos)
      << value.what();
  const CaseError nul = errorFor(kMinimal2d + std::string("a\0b: 1\n", 7));
  expectOneShortLine(nul);
  // Unicode line and paragraph separators, C1 controls and the invisible BOM are escaped too.
  const CaseError unicode = errorFor(kMinimal2d + "\u2028na\u0085me\ufeff: 1\n");
  EXPECT_NE(std::string(unicode.what()).find("inline.yaml:7: \\u2028na\\u0085me\\ufeff: unknown"),
            std::string::npos)
      << unicode.what();
  // A quoted key with spaces or ": " is shown quoted, so the message still reads one way.
  const CaseError spaced = errorFor(kMinimal2d + "\"  grid: [1]\": 1\n");
  EXPECT_NE(std::string(spaced.what()).find("inline.yaml:7: \"  grid: [1]\": unknown key"),
            std::string::npos)
      << spaced.what();
}

TEST(CaseParser, LongAllowedListsAreShortened) {
  const CaseError e = errorFor(kMinimal2d + "output: {monitors: [volume, energy]}\n");
  expectOneShortLine(e);
  EXPECT_NE(std::string(e.what()).find("unknown value 'energy' (allowed: volume, kinetic_energy, "
                                       "front"),
            std::string::npos)
      << e.what();
  EXPECT_NE(std::string(e.what()).find(" more (docs/case-format.md))"), std::string::npos);
}

TEST(CaseParser, CrAndCrLfLineEndings) {
  const std::string text = kMinimal2d + "physics: {slope_deg: 10}\n";
  const CaseConfig lf = parseCase(text);
  for (const std::string ending : {"\r\n", "\r"}) {
    std::string converted;
    for (const char c : text) converted += c == '\n' ? ending : std::string(1, c);
    const CaseConfig c = parseCase(converted, "inline.yaml");
    EXPECT_EQ(c.name, "minimal");
    EXPECT_EQ(c.grid.cells, lf.grid.cells);
    EXPECT_EQ(c.physics.gravity, lf.physics.gravity);
    EXPECT_EQ(c.lineOf("physics.slope_deg"), 7);
    // Errors count lines as the editor shows them.
    std::string broken = converted;
    broken.replace(broken.find("0.5"), 3, "-1");
    const CaseError e = errorFor(broken);
    EXPECT_EQ(e.line(), 6) << e.what();
    EXPECT_EQ(e.key(), "time.end");
  }
}

TEST(CaseParser, SyntaxErrorsNameAKeyAndALine) {
  struct Broken {
    std::string text;
    int line;
    std::string key;
  };
  const Broken cases[] = {
      // An unclosed '[': yaml-cpp stops at the next key; the key is where the '[' opened.
      {"name: a\ngrid:\n  extent: [1.0, 1.0\n  cells: [10, 10]\ntime:\n  end: 1\n", 4,
       "grid.extent"},
      {"name: a\ngrid:\n  cells: {a: 1\ntime: {end: 1}\n", 4, "grid.cells"},
      {"name: a\ntime:\n\tend: 1.0\n", 3, "time.end"},
      {"\n,\nname: x\n", 2, "(top level)"},
      {"name: a\n&x\n", 2, "name"},
      {"", 1, "(top level)"},
      {"just text", 1, "(top level)"},
      {"name: a\n---\nname: b\n", 2, "(top level)"},
  };
  for (const Broken& broken : cases) {
    SCOPED_TRACE(broken.text);
    const CaseError e = errorFor(broken.text);
    expectOneShortLine(e);
    EXPECT_EQ(e.line(), broken.line) << e.what();
    EXPECT_EQ(e.key(), broken.key) << e.what();
  }
}

TEST(CaseParser, GravityMagnitudeGoesWithSlope) {
  const CaseConfig scaled =
      parseCase(kMinimal2d + "physics: {slope_deg: 30, gravity_magnitude: 1}\n");
  EXPECT_NEAR(scaled.physics.gravity[0], 0.5, 1e-15);
  EXPECT_NEAR(scaled.physics.gravity[1], -std::sqrt(3.0) / 2.0, 1e-15);
  const CaseConfig level = parseCase(kMinimal2d + "physics: {gravity_magnitude: 2.5}\n");
  EXPECT_EQ(level.physics.gravity[0], 0.0);
  EXPECT_EQ(level.physics.gravity[1], -2.5);
  // Without it, |g| = 9.81 exactly as before.
  const double theta = 30.0 * std::numbers::pi / 180.0;
  const CaseConfig standard = parseCase(kMinimal2d + "physics: {slope_deg: 30}\n");
  EXPECT_EQ(standard.physics.gravity[0], 9.81 * std::sin(theta));
  EXPECT_EQ(standard.physics.gravity[1], -9.81 * std::cos(theta));
  EXPECT_EQ(parseCase(kMinimal2d).physics.gravity[1], -9.81);

  const CaseError both =
      errorFor(kMinimal2d + "physics:\n  gravity: [0, -1]\n  gravity_magnitude: 1\n");
  EXPECT_EQ(both.key(), "physics.gravity_magnitude");
  EXPECT_EQ(both.line(), 9);
  EXPECT_NE(both.problem().find("slope_deg"), std::string::npos);
  for (const char* bad : {"0", "-9.81", ".nan", "fast"}) {
    const CaseError e = errorFor(kMinimal2d + "physics: {gravity_magnitude: " + bad + "}\n");
    EXPECT_EQ(e.key(), "physics.gravity_magnitude") << bad;
  }
}

// Patches of a 3-D side: a box along its two tangential axes, left-out axes spanning the side,
// faces chosen by their centres (low <= centre < high).
TEST(CaseParser, RichardsPatchesOfA3dSide) {
  const CaseConfig config = parseCase(R"(name: slab
grid: {dimension: 3, extent: [4.0, 2.0, 1.0], cells: [8, 4, 2]}
time: {end: 10.0}
solver: {type: richards}
richards:
  soils: {sand: {model: brooks_corey, theta_r: 0.1, theta_s: 0.4, air_entry: 0.3, lambda: 2.0,
                 saturated_conductivity: 1.0e-5}}
  initial: {head: -1.0}
  boundaries:
    z_max:
      type: flux
      value: 0.0
      patches:
        - {name: strip, x: [1.0, 2.0], type: flux, value: 1.0e-6}
        - {name: corner, x: [2.0, 4.0], y: [0.0, 0.5], type: total_head, value: 0.8}
output: {monitors: [strip_inflow, corner_outflow_volume, z_max_inflow]}
)");
  const std::vector<BoundaryPatchConfig>& patches = config.richards.patches;
  ASSERT_EQ(patches.size(), 2u);
  EXPECT_EQ(patches[0].name, "strip");
  EXPECT_EQ(patches[0].side, kSideZMax);
  EXPECT_EQ(patches[0].condition.kind, RichardsBoundaryConfig::Kind::Flux);
  EXPECT_DOUBLE_EQ(patches[0].condition.value, 1.0e-6);
  EXPECT_DOUBLE_EQ(patches[0].lo[1], 0.0);  // y left out: the whole side
  EXPECT_DOUBLE_EQ(patches[0].hi[1], 2.0);
  EXPECT_EQ(patches[1].condition.kind, RichardsBoundaryConfig::Kind::TotalHead);
  EXPECT_EQ(config.richards.boundaries[kSideZMax].kind, RichardsBoundaryConfig::Kind::Flux);
  // Face centres on z_max: x = 0.25, 0.75, ...; y = 0.25, 0.75, ...
  EXPECT_TRUE(patches[0].covers({1.25, 1.75, 1.0}, 2, 3));
  EXPECT_FALSE(patches[0].covers({2.25, 1.75, 1.0}, 2, 3));
  EXPECT_TRUE(patches[1].covers({2.25, 0.25, 1.0}, 2, 3));
  EXPECT_FALSE(patches[1].covers({2.25, 0.75, 1.0}, 2, 3));
}

// The monitors of the water through one boundary: "<boundary>_<in|out>flow[_volume]"; the longer
// suffix wins, so a boundary name may itself end in "_inflow".
TEST(CaseParser, BoundaryFlowMonitorNames) {
  const auto toe = boundaryFlowMonitor("toe_drain_outflow_volume");
  ASSERT_TRUE(toe.has_value());
  EXPECT_EQ(toe->boundary, "toe_drain");
  EXPECT_TRUE(toe->outflow);
  EXPECT_TRUE(toe->cumulative);
  const auto side = boundaryFlowMonitor("x_min_inflow");
  ASSERT_TRUE(side.has_value());
  EXPECT_EQ(side->boundary, "x_min");
  EXPECT_FALSE(side->outflow);
  EXPECT_FALSE(side->cumulative);
  const auto nested = boundaryFlowMonitor("a_inflow_inflow");
  ASSERT_TRUE(nested.has_value());
  EXPECT_EQ(nested->boundary, "a_inflow");
  EXPECT_FALSE(boundaryFlowMonitor("_inflow").has_value());
  EXPECT_FALSE(boundaryFlowMonitor("inflow").has_value());
  EXPECT_FALSE(boundaryFlowMonitor("water_volume").has_value());
}

}  // namespace
}  // namespace granflow
