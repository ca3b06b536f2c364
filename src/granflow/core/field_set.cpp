#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "granflow/core/field_set.hpp"

namespace granflow {

std::string FieldSet::storedName(const std::string& name) const {
  const auto it = renamed_.find(name);
  return it != renamed_.end() ? it->second : prefix_ + name;
}

std::vector<std::string> FieldSet::storedNames() const {
  std::vector<std::string> names;
  for (const auto& entry : *fields_) names.push_back(entry.first);
  return names;
}

Field& FieldSet::add(const std::string& name, Location where) {
  if (has(name)) throw std::logic_error("field '" + storedName(name) + "' defined twice");
  auto& slot = (*fields_)[storedName(name)];
  slot = std::make_unique<Field>(grid_, where, storedName(name));
  return *slot;
}

Field& FieldSet::get(const std::string& name) {
  return const_cast<Field&>(static_cast<const FieldSet&>(*this).get(name));
}

const Field& FieldSet::get(const std::string& name) const {
  const auto it = fields_->find(storedName(name));
  if (it == fields_->end()) throw std::out_of_range("no field named '" + storedName(name) + "'");
  return *it->second;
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
  const int dim = grid.dimension();
  std::array<double, 3> h{};
  std::array<std::ptrdiff_t, 3> up{};  // the high face from the low one, along a
  for (int a = 0; a < dim; ++a) {
    h[a] = grid.spacing(a);
    up[a] = u[a].stride(a);
  }
  const IndexBox& cells = grid.ownedCells();
  const int i0 = cells.lo[0], count = cells.size[0];
  double rate = 0.0;
  forEachRow(cells, [&](int j, int k) {
    std::array<const double*, 3> row{};  // the low faces of the row's first cell
    for (int a = 0; a < dim; ++a) row[a] = u[a].pointer(i0, j, k);
    for (int i = 0; i < count; ++i) {
      double sum = 0.0;
      for (int a = 0; a < dim; ++a) {
        const double* v = row[a] + i;
        sum += std::max(std::abs(v[0]), std::abs(v[up[a]])) / h[a];
      }
      rate = std::max(rate, sum);
    }
  });
  return grid.max(rate);
}

}  // namespace granflow
