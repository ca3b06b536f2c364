#pragma once
// Small geometric types shared by the configuration, the core and the numerics: a point or vector
// by grid axis, and the shape of an initial (or porous) region.

#include <array>
#include <string>
#include <vector>

namespace granflow {

using Vec3 = std::array<double, 3>;

// Initial regions fill the heavy phase (gamma = 1) with `material`, in order; later regions win.
struct RegionConfig {
  enum class Kind { Box, Polygon, Height, Disk };
  Kind kind = Kind::Box;
  std::string material;
  Vec3 min{0, 0, 0}, max{0, 0, 0};            // Box: corners
  std::vector<std::array<double, 2>> points;  // Polygon (x, z vertices, 2-D only) or
                                              // Height: (x, h) table, piecewise linear in x
  Vec3 centre{0, 0, 0};                       // Disk (a sphere in 3-D)
  double radius = 0.0;
  int line = 0;  // line in the case file, for later error messages
};

}  // namespace granflow
