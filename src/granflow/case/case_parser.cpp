// Case-file parser: YAML text -> validated CaseConfig (schema: docs/case-format.md).
//
// Each section has its own small parse function, in the files beside this one (section_parsers.hpp:
// grid, time, physics, boundaries and gate in domain_parser.cpp, materials, regions, output; the
// solver in solver_registry.cpp; porous, richards, mixture). The sets of material models, region
// types, boundary kinds, solvers and prescribed velocities are tables there, so a new entry is one
// line (plus its reader function). All checks throw CaseError through the helpers in
// case_yaml.hpp. This file reads the whole document and the solver options.

#include "granflow/case/case_parser.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "granflow/case/case_yaml.hpp"
#include "granflow/case/mixture_parser.hpp"
#include "granflow/case/porous_parser.hpp"
#include "granflow/case/richards_parser.hpp"
#include "granflow/case/section_parsers.hpp"
#include "granflow/case/solver_registry.hpp"

namespace granflow {

namespace {

using namespace case_detail;

// ---------------------------------------------------------------------------------------------
// solver_options

constexpr std::string_view kOptionPrefixes[] = {"ns",     "vof",      "viscous",      "richards",
                                                "porous", "water_ns", "water_viscous"};

}  // namespace

std::vector<std::string> solverOptionPrefixes() {
  return {std::begin(kOptionPrefixes), std::end(kOptionPrefixes)};
}

namespace {

// Catches a value that lost its dashes, e.g. "ksp_type cg"; PETSc itself checks the rest.
bool startsWithOption(const std::string& text) {
  std::istringstream words(text);
  std::string first;
  if (!(words >> first)) return true;  // empty: no options
  return first.size() >= 2 && first[0] == '-' && std::isalpha(static_cast<unsigned char>(first[1]));
}

std::map<std::string, std::string> parseSolverOptions(const Value& v) {
  const Map map(v);
  map.allowOnly(kOptionPrefixes, "solver_options prefix");
  std::map<std::string, std::string> options;
  for (const auto& [prefix, entry] : map.entries()) {
    std::string text = toString(entry);
    if (!startsWithOption(text))
      entry.fail("expected PETSc options such as \"-ksp_type cg\", got '" + text + "'");
    options.emplace(prefix, std::move(text));
  }
  return options;
}

// ---------------------------------------------------------------------------------------------
// the whole case

constexpr std::string_view kTopKeys[] = {"name",    "description", "grid",           "time",
                                         "physics", "materials",   "initial",        "boundaries",
                                         "output",  "solver",      "solver_options", "gate",
                                         "porous",  "richards",    "mixture"};

int markLine(const YAML::Mark& mark) {
  return mark.line >= 0 ? mark.line + 1 : 0;
}

CaseConfig parseDocument(const YAML::Node& root, const std::string& file) {
  const Map top(Value{root, "", markLine(root.Mark()), &file});
  top.allowOnly(kTopKeys);
  CaseConfig config;
  config.source_path = file;
  const Value name = top.require("name");
  config.name = toString(name);
  checkName(name, config.name);
  if (auto description = top.find("description")) config.description = toString(*description);

  config.grid = parseGrid(top.require("grid"));
  config.time = parseTime(top.require("time"));
  config.materials = parseMaterials(section(top, "materials"));
  config.regions = parseInitial(section(top, "initial"), config.grid, config.materials);
  config.physics =
      parsePhysics(section(top, "physics"), config.grid, config.materials, config.regions);
  config.boundaries = parseBoundaries(section(top, "boundaries"), config.grid.dimension);
  config.output = parseOutput(section(top, "output"), config.time.end);
  // Without a solver section the defaults stand: advection with zero velocity.
  if (auto solver = top.find("solver")) {
    config.solver = parseSolver(*solver, config.grid.dimension);
    checkSolverMaterials(*solver, config);
    // Default splitting: projected for a non-Newtonian heavy phase (a yield stress must meet
    // the weight in the same step, and the result must not depend on Δt), standard otherwise
    // (one pressure solve per step) and with porous media (their drag belongs to one projection).
    const auto heavy = config.materials.find(config.physics.heavy_material);
    if (!Map(*solver).has("pressure_splitting") && heavy != config.materials.end() &&
        !heavy->second.newtonian() && !top.has("porous"))
      config.solver.pressure_splitting = PressureSplitting::Projected;
  }
  config.solver_options = parseSolverOptions(section(top, "solver_options"));
  if (auto gate = top.find("gate")) config.gate = parseGate(*gate, config.grid, config.solver);
  for (const Side& side : kSides)
    if (config.boundaries[side.index].friction_coefficient &&
        !registrationOf(config.solver.type).two_phases)
      Map(section(top, "boundaries"))
          .require(side.name)
          .fail("coulomb_slip needs solver.type " + twoPhaseSolverNames());
  config.porous = parsePorous(section(top, "porous"), config);
  parseRichardsSection(top, config);
  parseMixtureSection(top, config);
  config.key_lines = keyLines(root);
  return config;
}

// Every refusal names a line and a key: where the parser has neither (the file does not parse, or
// the error concerns no node), they are found from the text.
CaseConfig parseText(const std::string& raw_text, const std::string& file) {
  const std::string text = normaliseLineEndings(raw_text);
  try {
    return parseDocument(loadSingleDocument(text, file), file);
  } catch (const CaseError& e) {
    if (e.line() > 0 && !e.key().empty()) throw;
    const int line = std::max(e.line(), 1);
    throw CaseError(file, line, e.key().empty() ? keyPathAtLine(text, line) : e.key(), e.problem());
  } catch (const YAML::ParserException& e) {
    const int line = std::max(markLine(e.mark), 1);
    // An unclosed '[' or '{' belongs to the key where it opened.
    const std::optional<int> opened =
        e.msg.find("flow") != std::string::npos ? unclosedFlowLine(text, line) : std::nullopt;
    const std::string where =
        opened && *opened != line ? " (opened on line " + std::to_string(*opened) + ")" : "";
    throw CaseError(file, line, keyPathAtLine(text, opened.value_or(line)),
                    "YAML syntax error: " + e.msg + where);
  } catch (const YAML::Exception& e) {
    const int line = std::max(markLine(e.mark), 1);
    throw CaseError(file, line, keyPathAtLine(text, line), "invalid YAML: " + e.msg);
  } catch (const std::exception& e) {
    throw CaseError(file, 1, kTopLevel, std::string("cannot read the case: ") + e.what());
  }
}

// Runs `read`, turning every exception into a CaseError: callers rely on catching only that.
template <typename Read>
CaseConfig withCaseErrors(const std::string& file, Read read) {
  try {
    return read();
  } catch (const CaseError&) {
    throw;
  } catch (const std::exception& e) {
    throw CaseError(file, 0, "", std::string("cannot read the case: ") + e.what());
  } catch (...) {
    throw CaseError(file, 0, "", "cannot read the case: unknown error");
  }
}

}  // namespace

Value case_detail::section(const Map& top, std::string_view key) {
  if (auto value = top.find(key)) return *value;
  return top.value().child(std::string(key), top.value().line);
}

std::vector<SectionKeys> acceptedKeys() {
  const auto list = [](auto&&... parts) {
    std::vector<std::string> keys;
    const auto add = [&](const auto& part) {
      for (std::string_view key : part) keys.emplace_back(key);
    };
    (add(parts), ...);
    return keys;
  };
  const std::string_view suction[] = {kSuctionKey};
  std::vector<std::string_view> solver_keys;
  for (const SolverRegistration& solver : solverRegistry())
    for (std::string_view key : solver.keys)
      if (std::find(solver_keys.begin(), solver_keys.end(), key) == solver_keys.end())
        solver_keys.push_back(key);
  return {{"Top level", list(kTopKeys)},
          {"grid", list(kGridKeys)},
          {"time", list(kTimeKeys)},
          {"physics", list(kPhysicsKeys)},
          {"materials", list(kNewtonianKeys, kRegularisationKeys, suction)},
          {"initial", list(kInitialKeys)},
          {"boundaries", list(kSideNames3d)},
          {"output", list(kOutputKeys)},
          {"solver", list(solver_keys)},
          {"gate", list(kGateKeys)},
          {"porous", list(case_detail::porousKeys())},
          {"richards", list(case_detail::richardsKeys())},
          {"mixture", list(case_detail::mixtureKeys())},
          {"mixture.dilatancy", list(case_detail::mixtureDilatancyKeys())},
          {"solver_options", list(kOptionPrefixes)}};
}

CaseConfig parseCase(const std::string& yaml_text, const std::string& source_name) {
  return withCaseErrors(source_name, [&] { return parseText(yaml_text, source_name); });
}

std::string readCaseText(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw CaseError(path, 0, "", "cannot open the case file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path, 0, "", "cannot open the case file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw CaseError(path, 0, "", "cannot read the case file");
  return text.str();
}

CaseConfig loadCase(const std::string& path) {
  return withCaseErrors(path, [&] { return parseText(readCaseText(path), path); });
}

}  // namespace granflow
