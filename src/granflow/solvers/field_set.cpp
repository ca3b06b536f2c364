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

}  // namespace granflow
