// Assembly of the pressure Poisson matrix and of the open-side right-hand-side terms from the
// face coefficients (pressure_poisson.hpp).
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/linear/distributed_multigrid.hpp"
#include "granflow/linear/pressure_poisson.hpp"
#include "granflow/linear/stopwatch.hpp"
#include "granflow/linear/structured_multigrid.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

// Gathers a face field's owned values with their neighbours into a pooled local vector.
class GatheredFace {
 public:
  GatheredFace(const Field& field) : dm_(field.grid().dm(field.location())) {
    GF_PETSC(DMGetLocalVector(dm_, &local_));
    GF_PETSC(DMGlobalToLocalBegin(dm_, field.global(), INSERT_VALUES, local_));
    GF_PETSC(DMGlobalToLocalEnd(dm_, field.global(), INSERT_VALUES, local_));
    GF_PETSC(VecGetArrayRead(local_, &data_));
    view_ = ConstFieldView(data_, field.ghosted());
  }
  ~GatheredFace() {
    VecRestoreArrayRead(local_, &data_);
    DMRestoreLocalVector(dm_, &local_);
  }
  GatheredFace(const GatheredFace&) = delete;
  GatheredFace& operator=(const GatheredFace&) = delete;
  const ConstFieldView& view() const { return view_; }

 private:
  DM dm_;
  Vec local_ = nullptr;
  const PetscScalar* data_ = nullptr;
  ConstFieldView view_;
};

}  // namespace

void PressurePoisson::assemble(const std::array<const Field*, 3>& beta,
                               const AtmosphericPressure& p_atmosphere) {
  const auto start = std::chrono::steady_clock::now();
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  std::vector<std::unique_ptr<GatheredFace>> faces;
  for (int a = 0; a < dim; ++a) {
    if (!beta[a] || beta[a]->location() != Location::faceNormalTo(a))
      throw std::invalid_argument("PressurePoisson::assemble: beta[" + std::to_string(a) +
                                  "] must be a field on the faces normal to axis " +
                                  std::to_string(a));
    faces.push_back(std::make_unique<GatheredFace>(*beta[a]));
  }
  std::array<double, 3> inv_h2{0, 0, 0};
  std::array<int, 3> n{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  std::array<BoundaryKind, 3> low{}, high{};
  for (int a = 0; a < dim; ++a) {
    inv_h2[a] = 1.0 / (grid.spacing(a) * grid.spacing(a));
    n[a] = grid.cells(a);
    periodic[a] = grid.periodic(a);
    low[a] = sides_[sideOf(a, false, dim)];
    high[a] = sides_[sideOf(a, true, dim)];
  }

  // One rank: the values go straight into the AIJ arrays (the DMDA pattern holds every stencil
  // entry, so the slots are found once); the structured multigrid's fine level is filled alike.
  PetscBool is_seqaij = PETSC_FALSE;
  GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(matrix_), MATSEQAIJ, &is_seqaij));
  const bool direct = is_seqaij && grid.ranks() == 1;
  const IndexBox& owned = grid.ownedCells();
  const std::size_t slots = static_cast<std::size_t>(1 + 2 * dim);
  if (direct && row_offsets_.empty()) {
    PetscInt rows = 0;
    const PetscInt *ia = nullptr, *ja = nullptr;
    PetscBool done = PETSC_FALSE;
    GF_PETSC(MatGetRowIJ(matrix_, 0, PETSC_FALSE, PETSC_FALSE, &rows, &ia, &ja, &done));
    if (!done || static_cast<std::size_t>(rows) != owned.count())
      throw std::logic_error("PressurePoisson::assemble: unexpected matrix layout");
    row_offsets_.assign(owned.count() * slots, -1);
    auto find = [&](PetscInt row, PetscInt column) {
      for (PetscInt q = ia[row]; q < ia[row + 1]; ++q)
        if (ja[q] == column) return q;
      throw std::logic_error("PressurePoisson::assemble: stencil entry missing from the matrix");
    };
    forEach(owned, [&](int i, int j, int k) {
      const std::array<int, 3> cell{i, j, k};
      const PetscInt row = i + n[0] * (j + n[1] * k);
      PetscInt* slot = &row_offsets_[static_cast<std::size_t>(row) * slots];
      slot[0] = find(row, row);
      for (int a = 0; a < dim; ++a)
        for (int up = 0; up < 2; ++up) {
          std::array<int, 3> nb = cell;
          nb[static_cast<std::size_t>(a)] += up ? 1 : -1;
          int& m = nb[static_cast<std::size_t>(a)];
          if (m < 0 || m >= n[static_cast<std::size_t>(a)]) {
            if (!periodic[static_cast<std::size_t>(a)]) continue;
            m = (m + n[static_cast<std::size_t>(a)]) % n[static_cast<std::size_t>(a)];
          }
          slot[1 + 2 * a + up] = find(row, nb[0] + n[0] * (nb[1] + n[1] * nb[2]));
        }
    });
    value_count_ = ia[rows];
    GF_PETSC(MatRestoreRowIJ(matrix_, 0, PETSC_FALSE, PETSC_FALSE, &rows, &ia, &ja, &done));
  }
  PetscScalar* values = nullptr;
  if (direct) {
    GF_PETSC(MatSeqAIJGetArray(matrix_, &values));
    std::fill(values, values + value_count_, 0.0);
  } else if (!operator_) {
    GF_PETSC(MatZeroEntries(matrix_));
  }
  StructuredMultigrid::Level* fine = structured_ ? &structured_->levels[0] : nullptr;
  if (fine) {
    for (int a = 0; a < dim; ++a) {
      std::fill(fine->w[static_cast<std::size_t>(a)].begin(),
                fine->w[static_cast<std::size_t>(a)].end(), 0.0);
      std::fill(fine->e[static_cast<std::size_t>(a)].begin(),
                fine->e[static_cast<std::size_t>(a)].end(), 0.0);
    }
    std::fill(fine->iso.begin(), fine->iso.end(), 0.0);
  }
  PetscScalar* boundary_data = nullptr;
  GF_PETSC(VecGetArray(boundary_rhs_, &boundary_data));
  if (direct && fine) {
    // One rank with the structured multigrid: flat sweeps. Per axis, the coupling across each
    // cell's low face (wrapped when periodic, 0 on a wall or a blocked face) and the Dirichlet
    // terms of open faces; then every row from them.
    const std::size_t nx = static_cast<std::size_t>(n[0]), ny = static_cast<std::size_t>(n[1]),
                      nz = static_cast<std::size_t>(n[2]);
    const std::size_t cells = nx * ny * nz;
    std::fill(boundary_data, boundary_data + cells, 0.0);
    for (int a = 0; a < dim; ++a) {
      const std::size_t axis = static_cast<std::size_t>(a);
      const ConstFieldView& b = faces[axis]->view();
      double* w = fine->w[axis].data();
      double* e = fine->e[axis].data();
      const std::size_t na = static_cast<std::size_t>(n[axis]);
      const bool open_low = low[axis] == BoundaryKind::Open,
                 open_high = high[axis] == BoundaryKind::Open;
      for (std::size_t k = 0; k < nz; ++k)
        for (std::size_t j = 0; j < ny; ++j) {
          const double* row = &b(0, static_cast<int>(j), static_cast<int>(k));
          const std::size_t base = nx * (j + ny * k);
          const std::size_t index[3] = {0, j, k};
          for (std::size_t i = 0; i < nx; ++i) {
            const double coefficient = row[i] * inv_h2[axis];
            w[base + i] = coefficient > 0.0 ? coefficient : 0.0;
          }
          if (periodic[axis]) continue;
          // Boundary faces: the low one of the first cell, the high one of the last.
          // The boundary face of cell (i, j, k) on side `up` of this axis (one rank: global
          // indices are local ones).
          auto wall = [&](std::size_t c, double coefficient, bool open, std::size_t i, bool up) {
            if (!(coefficient > 0.0) || !open) return;
            e[c] += 2.0 * coefficient;
            const std::array<int, 3> cell{static_cast<int>(i), static_cast<int>(j),
                                          static_cast<int>(k)};
            boundary_data[c] +=
                2.0 * coefficient * boundaryFaceAtmosphere(grid, p_atmosphere, a, up, cell);
          };
          if (a == 0) {
            w[base] = 0.0;
            wall(base, row[0] * inv_h2[0], open_low, 0, false);
            wall(base + nx - 1, row[nx] * inv_h2[0], open_high, nx - 1, true);
          } else if (index[axis] == 0 || index[axis] == na - 1) {
            const int jj = static_cast<int>(j), kk = static_cast<int>(k);
            const double* high_row = a == 1 ? &b(0, jj + 1, kk) : &b(0, jj, kk + 1);
            for (std::size_t i = 0; i < nx; ++i) {
              if (index[axis] == 0) {
                wall(base + i, w[base + i], open_low, i, false);
                w[base + i] = 0.0;
              }
              if (index[axis] == na - 1)
                wall(base + i, high_row[i] * inv_h2[axis], open_high, i, true);
            }
          }
        }
    }
    for (std::size_t c = 0; c < cells; ++c) fine->iso[c] = 0.0;
    structured_->computeDiagonal(*fine);
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t c = i + nx * (j + ny * k);
          const std::size_t up[3] = {i + 1 < nx ? c + 1 : c + 1 - nx,
                                     j + 1 < ny ? c + nx : c + nx - nx * ny,
                                     k + 1 < nz ? c + nx * ny : c + nx * ny - cells};
          const PetscInt* slot = &row_offsets_[c * slots];
          if (!(fine->diag[c] > 0.0)) {  // an isolated cell: identity row
            fine->iso[c] = 1.0;
            fine->diag[c] = 1.0;
            fine->inv_diag[c] = 1.0;
          }
          values[slot[0]] += fine->diag[c];
          for (int a = 0; a < dim; ++a) {
            const std::size_t axis = static_cast<std::size_t>(a);
            if (slot[1 + 2 * a] >= 0) values[slot[1 + 2 * a]] -= fine->w[axis][c];
            if (slot[2 + 2 * a] >= 0) values[slot[2 + 2 * a]] -= fine->w[axis][up[axis]];
          }
        }
    fine = nullptr;  // done: the generic loop below is skipped
  } else {
    // The fine level of the structured (one rank) or distributed multigrid, if in use.
    std::array<double*, 3> fine_w{nullptr, nullptr, nullptr}, fine_e{nullptr, nullptr, nullptr};
    double* fine_iso = nullptr;
    if (fine) {
      for (int a = 0; a < dim; ++a) {
        fine_w[static_cast<std::size_t>(a)] = fine->w[static_cast<std::size_t>(a)].data();
        fine_e[static_cast<std::size_t>(a)] = fine->e[static_cast<std::size_t>(a)].data();
      }
      fine_iso = fine->iso.data();
    } else if (distributed_) {
      distributed_->clearFineCoefficients();
      for (int a = 0; a < dim; ++a) {
        fine_w[static_cast<std::size_t>(a)] = distributed_->fineCoupling(a);
        fine_e[static_cast<std::size_t>(a)] = distributed_->fineDirichlet(a);
      }
      fine_iso = distributed_->fineIdentity();
    }
    const FieldView boundary_rhs(boundary_data, grid.ownedCells());
    MatStencil row{};
    std::array<MatStencil, 7> columns{};
    std::array<PetscScalar, 7> entries{};
    forEach(grid.ownedCells(), [&](int i, int j, int k) {
      row.i = i;
      row.j = j;
      row.k = k;
      int count = 1;
      double diagonal = 0.0, rhs = 0.0;
      const std::array<int, 3> cell{i, j, k};
      const std::size_t local = static_cast<std::size_t>(
          (i - owned.lo[0]) +
          owned.size[0] * ((j - owned.lo[1]) + owned.size[1] * (k - owned.lo[2])));
      const PetscInt* slot = direct ? &row_offsets_[local * slots] : nullptr;
      for (int a = 0; a < dim; ++a) {
        const ConstFieldView& b = faces[static_cast<std::size_t>(a)]->view();
        for (bool up : {false, true}) {
          std::array<int, 3> face = cell;
          if (up) face[a] += 1;
          const double coefficient = b(face[0], face[1], face[2]) * inv_h2[a];
          if (coefficient <= 0.0) continue;  // blocked face: homogeneous Neumann
          const bool on_boundary = !periodic[a] && (up ? cell[a] == n[a] - 1 : cell[a] == 0);
          if (on_boundary) {
            if ((up ? high[a] : low[a]) != BoundaryKind::Open) continue;  // wall: Neumann
            diagonal += 2.0 * coefficient;  // Dirichlet p_atm at the face
            rhs += 2.0 * coefficient * boundaryFaceAtmosphere(grid, p_atmosphere, a, up, cell);
            if (fine_iso) fine_e[static_cast<std::size_t>(a)][local] += 2.0 * coefficient;
            continue;
          }
          diagonal += coefficient;
          if (fine_iso && !up) fine_w[static_cast<std::size_t>(a)][local] = coefficient;
          if (direct) {
            values[slot[1 + 2 * a + (up ? 1 : 0)]] -= coefficient;
            continue;
          }
          std::array<int, 3> neighbour = cell;
          neighbour[a] += up ? 1 : -1;
          MatStencil& column = columns[static_cast<std::size_t>(count)];
          column.i = neighbour[0];
          column.j = neighbour[1];
          column.k = neighbour[2];
          entries[static_cast<std::size_t>(count)] = -coefficient;
          ++count;
        }
      }
      const double diagonal_entry = diagonal > 0.0 ? diagonal : 1.0;  // isolated cell: identity row
      if (fine_iso && !(diagonal > 0.0)) fine_iso[local] = 1.0;
      boundary_rhs(i, j, k) = rhs;
      if (direct) {
        values[slot[0]] += diagonal_entry;
        return;
      }
      if (operator_) return;  // matrix-free: the multigrid's fine level is the operator
      columns[0] = row;
      entries[0] = diagonal_entry;
      const PetscErrorCode code =
          MatSetValuesStencil(matrix_, 1, &row, count, columns.data(), entries.data(), ADD_VALUES);
      if (code != 0) throwPetscFailure(code, "MatSetValuesStencil", __FILE__, __LINE__);
    });
    if (fine) structured_->computeDiagonal(*fine);
    if (distributed_) distributed_->updateFineLevel();
  }
  if (direct) GF_PETSC(MatSeqAIJRestoreArray(matrix_, &values));
  GF_PETSC(VecRestoreArray(boundary_rhs_, &boundary_data));
  if (!operator_) {
    GF_PETSC(MatAssemblyBegin(matrix_, MAT_FINAL_ASSEMBLY));
    GF_PETSC(MatAssemblyEnd(matrix_, MAT_FINAL_ASSEMBLY));
  }
  assembled_ = true;
  last_assembly_s_ = secondsSince(start);
}

}  // namespace granflow
