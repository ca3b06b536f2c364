#pragma once
// Initial regions of the heavy phase (boxes, disks/spheres, polygons, height profiles) and the
// volume fraction they cover in a cell, by sub-cell sampling. Pure geometry: no grid, no MPI.

#include <array>
#include <string>
#include <vector>

#include "granflow/core/geometry.hpp"
#include "granflow/grid/field.hpp"

namespace granflow {

// Whether point p (by grid axis: (x, z) in 2-D, (x, y, z) in 3-D) lies inside the region.
bool regionContains(const RegionConfig& region, int dimension, const Vec3& p);

// Whether all of a set of points inside the box [lo, hi] lie in the region (Inside), none does
// (Outside), or that cannot be told from the box alone (Unknown). Never wrong when it answers:
// for boxes and disks the test is that of regionContains on the box's nearest and farthest
// points, exact in floating point since rounding is monotone; for polygons and height profiles
// it is their bounding values with a margin far above round-off, else Unknown.
enum class RegionCover { Inside, Outside, Unknown };
RegionCover regionCover(const RegionConfig& region, int dimension, const Vec3& lo, const Vec3& hi);

// Initial heavy-phase fraction of the cell [lo, hi], from samples^dimension midpoint samples.
// At each sample the LAST region containing it decides: 1 if its material is `heavy_material`,
// 0 otherwise (so a region of the light material carves the heavy phase, e.g. a slot).
// Exact (0 or 1) for cells no region boundary crosses; error O(1/samples) in cut cells. Cells
// whose samples regionCover classifies for every region that decides them are not sampled: the
// result is the same, the cost that of a cut cell only where a boundary passes.
double initialFraction(const std::vector<RegionConfig>& regions, const std::string& heavy_material,
                       int dimension, const Vec3& lo, const Vec3& hi, int samples);

// The same fraction with every sample tested (what initialFraction does in cells it cannot
// decide from regionCover): the reference its shortcut must equal.
double sampledFraction(const std::vector<RegionConfig>& regions, const std::string& heavy_material,
                       int dimension, const Vec3& lo, const Vec3& hi, int samples);

// gamma (a cell field, owned values) ← the fraction of each cell inside the regions of
// `material` (initialFraction with samples² sub-cell points, samples³ in 3-D).
void fillInitialFraction(Field& gamma, const std::vector<RegionConfig>& regions,
                         const std::string& material, int samples = 16);

}  // namespace granflow
