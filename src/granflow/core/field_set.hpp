#pragma once
// The fields of a run by name (the state every solver, diagnostic and writer shares), and the
// small helpers on its face velocities.

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "granflow/grid/field.hpp"

namespace granflow {

// Fields by name. Standard names: gamma, density, viscosity, pressure (cells) and
// velocity_x / velocity_y / velocity_z (faces normal to each axis; in 2-D velocity_x, velocity_z).
// A namespace of a set (FieldSet(parent, prefix, renamed)) holds a second flow's fields under
// the standard names, stored in the parent's set as prefix + name or under the name `renamed`
// gives (the coupled solver's pore water: gamma is the parent's water_gamma), so that the
// driver's checkpoints, rollbacks and outputs see them without copies.
class FieldSet {
 public:
  explicit FieldSet(const Grid& grid)
      : grid_(grid), fields_(std::make_shared<std::map<std::string, std::unique_ptr<Field>>>()) {}
  FieldSet(FieldSet& parent, std::string prefix, std::map<std::string, std::string> renamed)
      : grid_(parent.grid_),
        fields_(parent.fields_),
        prefix_(parent.storedName(std::move(prefix))),
        renamed_(std::move(renamed)) {}
  Field& add(const std::string& name, Location where);
  Field& get(const std::string& name);  // throws std::out_of_range naming the field
  const Field& get(const std::string& name) const;
  bool has(const std::string& name) const { return fields_->count(storedName(name)) != 0; }
  // The name `name` of this set has in the set that stores it.
  std::string storedName(const std::string& name) const;
  const Grid& grid() const { return grid_; }
  // The stored names of every field of the whole set (this namespace's and its parent's), sorted.
  std::vector<std::string> storedNames() const;

 private:
  const Grid& grid_;
  std::shared_ptr<std::map<std::string, std::unique_ptr<Field>>> fields_;
  std::string prefix_;
  std::map<std::string, std::string> renamed_;
};

// Name of the face-velocity field normal to grid axis `axis`.
std::string velocityFieldName(int axis, int dimension);

// Read access to the ghosted arrays of every velocity component at once (views of unused axes
// are empty). The ghosts must be up to date.
class GhostedVelocity {
 public:
  explicit GhostedVelocity(const FieldSet& fields);
  const std::array<ConstFieldView, 3>& views() const { return views_; }
  const ConstFieldView& operator[](int axis) const {
    return views_[static_cast<std::size_t>(axis)];
  }

 private:
  std::vector<Field::Access<const double>> access_;
  std::array<ConstFieldView, 3> views_{};
};

// Collective: max over cells of sum_a max(|u_a| on the two faces) / h_a, in 1/s. The split-VOF
// bound (Weymouth & Yue) and the advective CFL are Δt <= CFL / rate. Ghosts up to date.
double courantRate(const FieldSet& fields);

}  // namespace granflow
