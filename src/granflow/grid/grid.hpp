#pragma once
// The distributed, uniform, staggered (MAC) grid.
//
// One PETSc DMDA per location, all with the same parallel decomposition:
//   cells        N0 x N1 (x N2)          pressure, gamma, rho, eta, ... at cell centres
//   faces axis a N_a + 1 points along a   velocity component u_a at the faces x_{a, i-1/2}
// (a periodic axis has N_a faces along itself: face N_a is face 0). Face index i along its own
// axis is the face on the LOW side of cell i, so cell i is bounded by faces i and i + 1; the
// extra face on the high boundary belongs to the last rank along that axis.
// In 2-D the axes are (x, z): axis 1 is vertical. In 3-D they are (x, y, z).
// Ghost layers (`ghost_width`, box stencil) surround every rank's part; at a non-periodic domain
// boundary they lie outside the domain and are filled by boundary-condition code, not by MPI.

#include <mpi.h>
#include <petscdmda.h>

#include <array>
#include <string>

#include "granflow/grid/field_view.hpp"

namespace granflow {

struct GridSpec {
  int dimension = 2;
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 3> extent{1, 1, 1};
  std::array<int, 3> cells{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  int ghost_width = 2;
};

// Where a field lives on the MAC cell.
struct Location {
  bool face = false;  // false: cell centre
  int axis = 0;       // for faces: the axis the face is normal to
  static Location cell() { return {false, 0}; }
  static Location faceNormalTo(int axis) { return {true, axis}; }
  bool operator==(const Location&) const = default;
};

class Grid {
 public:
  // Throws std::invalid_argument (on every rank) for a grid split by the ranks into blocks
  // thinner than the ghost width.
  Grid(MPI_Comm comm, const GridSpec& spec);
  ~Grid();
  Grid(const Grid&) = delete;
  Grid& operator=(const Grid&) = delete;

  const GridSpec& spec() const { return spec_; }
  int dimension() const { return spec_.dimension; }
  int verticalAxis() const { return spec_.dimension - 1; }
  int cells(int axis) const { return spec_.cells[axis]; }
  double spacing(int axis) const { return spacing_[axis]; }
  double origin(int axis) const { return spec_.origin[axis]; }
  double cellVolume() const;
  double cellCentre(int axis, int i) const {
    return spec_.origin[axis] + (i + 0.5) * spacing_[axis];
  }
  double faceCoordinate(int axis, int i) const { return spec_.origin[axis] + i * spacing_[axis]; }
  bool periodic(int axis) const { return spec_.periodic[axis]; }
  long long totalCells() const;

  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }

  DM dm(Location where) const;
  // Indices this rank owns, and its ghosted storage box, at a location.
  const IndexBox& owned(Location where) const { return owned_[slot(where)]; }
  const IndexBox& ghosted(Location where) const { return ghosted_[slot(where)]; }
  const IndexBox& ownedCells() const { return owned(Location::cell()); }
  // Whether this rank's part touches the low / high domain boundary of an axis.
  bool touchesLow(int axis) const { return ownedCells().lo[axis] == 0; }
  bool touchesHigh(int axis) const { return ownedCells().hi(axis) == spec_.cells[axis]; }
  // Number of global points of a location along an axis (cells, or faces).
  int points(Location where, int axis) const;

  // Collective reductions over all ranks.
  double sum(double local) const;
  double max(double local) const;
  double min(double local) const;
  long long sum(long long local) const;

 private:
  static int slot(Location where) { return where.face ? 1 + where.axis : 0; }
  void checkDecomposition() const;

  GridSpec spec_;
  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  std::array<double, 3> spacing_{1, 1, 1};
  std::array<DM, 4> dms_{nullptr, nullptr, nullptr, nullptr};  // cell, faces 0..2
  std::array<IndexBox, 4> owned_{}, ghosted_{};
};

}  // namespace granflow
