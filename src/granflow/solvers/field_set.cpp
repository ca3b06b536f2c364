#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "granflow/solvers/solver.hpp"

namespace granflow {

Field& FieldSet::add(const std::string& name, Location where) {
  if (has(name)) throw std::logic_error("field '" + name + "' defined twice");
  auto& slot = fields_[name];
  slot = std::make_unique<Field>(grid_, where, name);
  return *slot;
}

Field& FieldSet::get(const std::string& name) {
  const auto it = fields_.find(name);
  if (it == fields_.end()) throw std::out_of_range("no field named '" + name + "'");
  return *it->second;
}

const Field& FieldSet::get(const std::string& name) const {
  const auto it = fields_.find(name);
  if (it == fields_.end()) throw std::out_of_range("no field named '" + name + "'");
  return *it->second;
}

std::vector<std::string> FieldSet::names() const {
  std::vector<std::string> result;
  for (const auto& entry : fields_) result.push_back(entry.first);
  return result;
}

std::string velocityFieldName(int axis, int dimension) {
  static const char* kNames[3] = {"velocity_x", "velocity_y", "velocity_z"};
  const int physical = (dimension == 2 && axis == 1) ? 2 : axis;
  return kNames[physical];
}

GhostedVelocity::GhostedVelocity(const FieldSet& fields) {
  const int dim = fields.grid().dimension();
  access_.reserve(3);
  for (int a = 0; a < dim; ++a) {
    access_.push_back(fields.get(velocityFieldName(a, dim)).readGhosted());
    views_[static_cast<std::size_t>(a)] = access_.back().view();
  }
}

double courantRate(const FieldSet& fields) {
  const Grid& grid = fields.grid();
  const GhostedVelocity u(fields);
  double rate = 0.0;
  forEach(grid.ownedCells(), [&](int i, int j, int k) {
    double sum = 0.0;
    for (int a = 0; a < grid.dimension(); ++a) {
      std::array<int, 3> up{i, j, k};
      up[static_cast<std::size_t>(a)] += 1;
      sum +=
          std::max(std::abs(u[a](i, j, k)), std::abs(u[a](up[0], up[1], up[2]))) / grid.spacing(a);
    }
    rate = std::max(rate, sum);
  });
  return grid.max(rate);
}

}  // namespace granflow
