// Deterministic fuzzing of the case parser: a valid case is mutated at random (fixed seed) and
// every mutant must either parse or throw CaseError; anything else is a parser bug.

#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "granflow/case/case_parser.hpp"

namespace granflow {
namespace {

// Touches every section, so mutations reach every reader.
const std::string kSeedCase = R"(name: fuzz_case
description: "seed for mutations"
grid:
  dimension: 2
  origin: [0.0, 0.0]
  extent: [1.0, 1.0]
  cells: [32, 32]
time:
  end: 1.0
  cfl: 0.5
  max_dt: 0.01
  initial_dt: 1e-4
physics:
  gravity: [0, -9.81]
  heavy_material: water
  light_material: air
materials:
  water: {model: newtonian, density: 1000, viscosity: 1.0e-3}
  air:
    density: 1.0
    viscosity: 1.8e-5
initial:
  regions:
    - {type: box, material: water, min: [0, 0], max: [0.2, 0.4]}
    - {type: disk, material: water, centre: [0.5, 0.75], radius: 0.15}
    - {type: polygon, material: water, points: [[0,0],[0.2,0],[0.2,0.4]]}
    - type: height
      material: water
      profile: [[0, 0.1], [1.0, 0.3]]
boundaries:
  x_min: periodic
  x_max: periodic
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure]
  field_interval: 0.05
  monitors: [volume, kinetic_energy, front]
  monitor_interval: 0
  profile_times: [0.1, 0.2]
  checkpoint_interval: 0.5
  checkpoint_keep: 3
solver:
  type: advection
  advection_scheme: plic
  velocity:
    type: rotation
    centre: [0.5, 0.5]
    angular_velocity: 1.0
solver_options:
  ns: "-ksp_type cg -pc_type hypre"
)";

const std::vector<std::string> kTokens = {":",
                                          "[",
                                          "]",
                                          "{",
                                          "}",
                                          ",",
                                          "-",
                                          "- ",
                                          "-1",
                                          "0",
                                          "1e400",
                                          "-1e400",
                                          ".nan",
                                          ".inf",
                                          "\t",
                                          "\n",
                                          "  ",
                                          "#",
                                          "\"",
                                          "'",
                                          "&a ",
                                          "*a",
                                          "!!str ",
                                          "? ",
                                          "|",
                                          ">",
                                          "~",
                                          "null",
                                          "1.5",
                                          "2147483648",
                                          "x_min: periodic\n",
                                          "dimension: 3\n",
                                          "---\n",
                                          "%YAML 1.2\n",
                                          "\xff",
                                          std::string(1, '\0')};

class Mutator {
 public:
  explicit Mutator(unsigned seed) : random_(seed) {}

  void mutate(std::string& text) {
    if (text.empty()) text = token();
    switch (pick(8)) {
      case 0:  // overwrite one byte with any value
        text[pick(text.size())] = static_cast<char>(pick(256));
        break;
      case 1:  // delete a short run of bytes
        text.erase(pick(text.size()), 1 + pick(8));
        break;
      case 2:  // insert a token that is meaningful to YAML or to the schema
        text.insert(pick(text.size() + 1), token());
        break;
      case 3:  // truncate
        text.resize(pick(text.size()));
        break;
      case 4: {  // duplicate a line
        const auto [begin, end] = randomLine(text);
        text.insert(begin, text.substr(begin, end - begin));
        break;
      }
      case 5: {  // delete a line
        const auto [begin, end] = randomLine(text);
        text.erase(begin, end - begin);
        break;
      }
      case 6:  // start a line with a token, where YAML is most sensitive
        text.insert(randomLine(text).first, token());
        break;
      default:  // swap two bytes
        std::swap(text[pick(text.size())], text[pick(text.size())]);
        break;
    }
  }

  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(random_);
  }

 private:
  std::string token() { return kTokens[pick(kTokens.size())]; }

  // [begin, end) of a random line, including its newline.
  std::pair<std::size_t, std::size_t> randomLine(const std::string& text) {
    std::size_t begin = text.rfind('\n', pick(text.size()));
    begin = begin == std::string::npos ? 0 : begin + 1;
    std::size_t end = text.find('\n', begin);
    end = end == std::string::npos ? text.size() : end + 1;
    return {begin, end};
  }

  std::mt19937 random_;
};

TEST(CaseFuzz, SeedCaseIsValid) {
  EXPECT_NO_THROW(parseCase(kSeedCase, "fuzz.yaml"));
}

TEST(CaseFuzz, MutantsParseOrThrowCaseError) {
  constexpr int kMutants = 2000;
  Mutator mutator(20240611u);
  int parsed = 0, rejected = 0;
  for (int i = 0; i < kMutants; ++i) {
    std::string text = kSeedCase;
    const std::size_t mutations = 1 + mutator.pick(3);
    for (std::size_t m = 0; m < mutations; ++m) mutator.mutate(text);
    try {
      parseCase(text, "fuzz.yaml");
      ++parsed;
    } catch (const CaseError& e) {
      ++rejected;
      // Every message names the source, a line > 0 and a key, whatever went wrong, on one line
      // of at most 300 characters (issue 19).
      const std::string message = e.what();
      ASSERT_EQ(message.rfind("fuzz.yaml:", 0), 0u) << message;
      ASSERT_GT(e.line(), 0) << message;
      ASSERT_FALSE(e.key().empty()) << message;
      ASSERT_EQ(message.find_first_of(std::string("\n\r\0", 3)), std::string::npos) << message;
      ASSERT_LE(message.size(), 300u) << message;
      // The parser's last-resort conversion of foreign exceptions means a bug (such as bad_alloc
      // from a yaml-cpp loop).
      ASSERT_EQ(e.problem().rfind("cannot read the case", 0), std::string::npos)
          << e.what() << " for:\n"
          << text;
    } catch (const std::exception& e) {
      FAIL() << "mutant " << i << " threw " << e.what() << " for:\n" << text;
    } catch (...) {
      FAIL() << "mutant " << i << " threw a non-std exception for:\n" << text;
    }
  }
  // Both outcomes must occur, or the mutations are too weak or too destructive to test much.
  EXPECT_GT(parsed, kMutants / 20);
  EXPECT_GT(rejected, kMutants / 4);
}

}  // namespace
}  // namespace granflow
