#pragma once
// The `richards:` section of a case file (solver type richards): soils, initial head,
// boundary conditions, fixed points, profiles and numerics (docs/case-format.md, "Richards
// solver"). Used only by the case parser.

#include "granflow/case/case_config.hpp"
#include "granflow/case/case_yaml.hpp"

namespace granflow::case_detail {

// With solver type richards: reads the richards section into config.richards, rejects the
// flow-solver sections it replaces and sets the Richards defaults of output.fields and
// output.monitors. With another solver: fails if a richards section or a Richards-only output
// name is present. Throws CaseError.
void parseRichardsSection(const Map& top, CaseConfig& config);

// The keys of the section that docs/case-format.md lists in its "richards" tables (the doc test).
std::vector<std::string_view> richardsKeys();

}  // namespace granflow::case_detail
