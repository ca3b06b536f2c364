#pragma once
// The `mixture` section of a case file (docs/case-format.md): the coupled mixture solver's
// grains, pore water and pores (solvers/coupled_mixture.hpp). Used only by the case parser.

#include "granflow/case/case_config.hpp"
#include "granflow/case/case_yaml.hpp"

namespace granflow::case_detail {

// The boundaries section's reader (case_parser.cpp): every side, unset ones no-slip.
std::array<BoundaryConfig, 6> parseBoundarySection(const Value& v, int dimension);

// Needs config.grid, materials, physics, boundaries and solver parsed. The section is required
// with solver type coupled_mixture and refused with any other.
void parseMixtureSection(const Map& top, CaseConfig& config);

// The keys of the section that docs/case-format.md lists in its "mixture" tables (the doc test).
std::vector<std::string_view> mixtureKeys();
// The keys of mixture.dilatancy (its own table, section "mixture.dilatancy" of the document).
std::vector<std::string_view> mixtureDilatancyKeys();

}  // namespace granflow::case_detail
