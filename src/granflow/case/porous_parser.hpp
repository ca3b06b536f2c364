#pragma once
// The `porous` section of a case file (docs/case-format.md): porous-medium regions for the
// two-phase solver. Used only by the case parser.

#include "granflow/case/case_config.hpp"
#include "granflow/case/case_yaml.hpp"

namespace granflow::case_detail {

// The geometry of a region (box, disk, polygon, height) whose map may hold its type's keys less
// `material`, plus `extra_keys` (case_parser.cpp, shared with the initial regions).
RegionConfig parseRegionShape(const Value& v, const GridConfig& grid, Names extra_keys);

// Needs config.grid, materials, physics and solver parsed.
PorousConfig parsePorous(const Value& v, const CaseConfig& config);

// The keys of the section that docs/case-format.md lists in its "porous" tables (the doc test).
std::vector<std::string_view> porousKeys();

}  // namespace granflow::case_detail
