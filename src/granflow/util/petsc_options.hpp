#pragma once
// PETSc options from the case file's solver_options section: {"ns": "-ksp_type cg"} becomes the
// option -ns_ksp_type cg. The command line wins: an option it already set is left alone.

#include <map>
#include <string>
#include <vector>

namespace granflow {

// Splits "-a 1 -b -c x" into {{"-a","1"},{"-b",""},{"-c","x"}}. A token that does not start
// with '-' and follows no option throws std::invalid_argument.
std::vector<std::pair<std::string, std::string>> splitPetscOptions(const std::string& text);

void applyCaseSolverOptions(const std::map<std::string, std::string>& options_by_prefix);

}  // namespace granflow
