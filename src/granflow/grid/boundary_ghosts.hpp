#pragma once
// Filling ghost layers that lie outside a non-periodic domain boundary.

#include "granflow/grid/field.hpp"

namespace granflow {

// The part of a ghosted box beyond the low or high end of `axis`, whose in-domain indices are
// 0 .. points-1 (empty when the box does not reach past that end).
IndexBox outsideSlab(const IndexBox& ghosted, int axis, bool high, int points);

// Copies the nearest in-domain value into every ghost outside the domain (zero normal gradient),
// corners included. Call after field.updateGhosts(). Periodic axes are left to the exchange.
void extrapolateBoundaryGhosts(Field& field);

// Sets every ghost outside the domain to `value`.
void setBoundaryGhosts(Field& field, double value);

}  // namespace granflow
