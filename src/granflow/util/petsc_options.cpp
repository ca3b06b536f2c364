#include "granflow/util/petsc_options.hpp"

#include <petscsys.h>

#include <sstream>
#include <stdexcept>

#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {
bool isOptionName(const std::string& token) {
  // "-1e-3" is a value, "-ksp_type" a name.
  return token.size() > 1 && token[0] == '-' &&
         !std::isdigit(static_cast<unsigned char>(token[1])) && token[1] != '.';
}
}  // namespace

std::vector<std::pair<std::string, std::string>> splitPetscOptions(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> result;
  std::istringstream tokens(text);
  std::string token;
  while (tokens >> token) {
    if (isOptionName(token)) {
      result.emplace_back(token, "");
    } else if (!result.empty() && result.back().second.empty()) {
      result.back().second = token;
    } else {
      throw std::invalid_argument("'" + token + "' is not a PETSc option (options start with '-')");
    }
  }
  return result;
}

void applyCaseSolverOptions(const std::map<std::string, std::string>& options_by_prefix) {
  for (const auto& [prefix, text] : options_by_prefix) {
    for (const auto& [name, value] : splitPetscOptions(text)) {
      const std::string full = "-" + prefix + "_" + name.substr(1);
      PetscBool already = PETSC_FALSE;
      GF_PETSC(PetscOptionsHasName(nullptr, nullptr, full.c_str(), &already));
      if (already) continue;
      GF_PETSC(
          PetscOptionsSetValue(nullptr, full.c_str(), value.empty() ? nullptr : value.c_str()));
    }
  }
}

}  // namespace granflow
