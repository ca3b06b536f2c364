// The materials section of a case (docs/case-format.md, "materials"): each material's model
// built as the physics layer's RheologyModel (physics/rheology.hpp); and the checks of names.

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/case/section_parsers.hpp"
#include "granflow/physics/mixture_coupling.hpp"
#include "granflow/physics/rheology.hpp"

namespace granflow::case_detail {

namespace {

bool isNameChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '-';
}

// ---------------------------------------------------------------------------------------------
// materials

// The material models are the rheologies of physics/rheology.hpp (kRheologyModels): "newtonian"
// takes `viscosity`; every other model requires each of its parameters, and makeRheologyModel
// builds it and checks their ranges (its message names the parameter).

MaterialConfig parseMaterial(const std::string& name, const Value& v) {
  const Map map(v);
  MaterialConfig material;
  material.name = name;
  const RheologyModelInfo* model = &kRheologyModels[0];
  if (auto model_value = map.find("model")) model = &toEntry(*model_value, kRheologyModels);
  material.model_name = model->name;
  material.density = toNumber(map.require("density"), kPositive);
  if (model->kind == RheologyModelKind::Newtonian) {
    map.allowOnly(kNewtonianKeys);
    material.viscosity = optionalNumber(map, "viscosity", 0.0, kNonNegative);
    return material;
  }
  std::vector<std::string_view> allowed{"model", "density"};
  allowed.insert(allowed.end(), std::begin(kRegularisationKeys), std::end(kRegularisationKeys));
  for (const auto& parameter : model->parameters) allowed.push_back(parameter.name);
  // A saturated mixture may give its cohesion as a suction stress instead (eq 6.8).
  const bool saturated = model->kind == RheologyModelKind::SaturatedMixture ||
                         model->kind == RheologyModelKind::SaturatedMixtureMuOfI;
  if (saturated) allowed.push_back(kSuctionKey);
  map.allowOnly(allowed);
  std::optional<double> cohesion_from_suction;
  if (const auto suction = map.find("suction_stress")) {
    if (const auto cohesion = map.find("cohesion"))
      cohesion->fail("give either cohesion or suction_stress (c = -sigma_s tan phi), not both");
    const double sigma = toNumber(*suction, {-kMaxMagnitude, 0.0, false, false});
    const double friction =
        model->kind == RheologyModelKind::SaturatedMixture
            ? frictionCoefficientFromAngleDegrees(toNumber(map.require("friction_angle_deg")))
            : toNumber(map.require("mu_s"));
    cohesion_from_suction = cohesionFromSuctionStress(sigma, friction);
  }
  Regularisation& regularisation = material.regularisation;
  if (auto floor = map.find("strain_rate_floor"))
    regularisation.strain_rate_floor = toNumber(*floor, kPositive);
  if (auto low = map.find("viscosity_min"))
    regularisation.viscosity_min = toNumber(*low, kNonNegative);
  const auto high = map.find("viscosity_max");
  if (high) regularisation.viscosity_max = toNumber(*high, kPositive);
  if (const std::string error = validationError(regularisation); !error.empty())
    (high ? *high : v).fail(error);
  std::vector<double> values;
  for (const auto& parameter : model->parameters)
    values.push_back(parameter.name == "cohesion" && cohesion_from_suction
                         ? *cohesion_from_suction
                         : toNumber(map.require(std::string(parameter.name))));
  try {
    material.rheology = makeRheologyModel(model->name, values);
  } catch (const std::invalid_argument& error) {
    v.fail(error.what());
  }
  return material;
}

}  // namespace

// Names become folder and file names, so they are kept portable.
void checkName(const Value& v, const std::string& name) {
  if (name.empty()) v.fail("name must not be empty");
  if (!std::all_of(name.begin(), name.end(), isNameChar))
    v.fail("name '" + name + "' has characters outside [A-Za-z0-9_.-]");
  if (name == "." || name == "..") v.fail("name must not be '.' or '..'");
}

void checkMaterialDefined(const Value& v, const std::string& name, const Materials& materials) {
  if (materials.count(name)) return;
  if (materials.empty())
    v.fail("material '" + name + "' is not defined (no materials are defined)");
  std::vector<std::string_view> defined;
  for (const auto& [defined_name, material] : materials) defined.push_back(defined_name);
  v.fail("material '" + name + "' is not defined" + allowedSuffix(defined));
}

Materials parseMaterials(const Value& v) {
  Materials materials;
  const Map map(v);
  for (const auto& [name, entry] : map.entries()) {
    checkName(entry, name);
    materials.emplace(name, parseMaterial(name, entry));
  }
  return materials;
}

}  // namespace granflow::case_detail
