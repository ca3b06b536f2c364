#pragma once
// Filling ghost layers that lie outside a non-periodic domain boundary.

#include "granflow/grid/field.hpp"

namespace granflow {

// Copies the nearest in-domain value into every ghost outside the domain (zero normal gradient),
// corners included. Call after field.updateGhosts(). Periodic axes are left to the exchange.
void extrapolateBoundaryGhosts(Field& field);

// Sets every ghost outside the domain to `value`.
void setBoundaryGhosts(Field& field, double value);

}  // namespace granflow
