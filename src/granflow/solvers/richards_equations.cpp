// The discrete Richards equation of RichardsSolver (richards.hpp): the flux through each face
// (interior faces by the face conductivity rule; the boundary conditions, the seepage face
// decided face by face at every iterate, and the fixed points), the residual and its Jacobian
// (Newton, or Picard with K lagged), and the callbacks that hand them to SNES.

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "granflow/physics/atmospheric_boundary.hpp"
#include "granflow/solvers/richards.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {

namespace {

using Kind = RichardsBoundaryConfig::Kind;

// K on a face from the two cells' K (and its derivatives with respect to each), for the
// arithmetic, harmonic and upstream (by total head) means.
struct FaceK {
  double k, dk_a, dk_b;
};
using FaceRule = FaceConductivity;

FaceK faceConductivity(FaceRule rule, double ka, double kb, double ha, double hb) {
  if (rule == FaceRule::Harmonic) {
    const double sum = ka + kb;
    if (sum <= 0.0) return {0.0, 0.0, 0.0};
    return {2.0 * ka * kb / sum, 2.0 * kb * kb / (sum * sum), 2.0 * ka * ka / (sum * sum)};
  }
  if (rule == FaceRule::Upstream) return ha >= hb ? FaceK{ka, 1.0, 0.0} : FaceK{kb, 0.0, 1.0};
  return {0.5 * (ka + kb), 0.5, 0.5};
}

}  // namespace

// ---- residual --------------------------------------------------------------------------------

// SNES evaluates the Jacobian at the iterate of the last residual (often in another Vec): an
// iterate equal to the one loaded is not evaluated again (the soil functions are the cost).
void RichardsSolver::loadIterate(Vec x) {
  if (iterate_loaded_) {
    PetscBool same = PETSC_FALSE;
    GF_PETSC(VecEqual(x, iterate_->global(), &same));
    if (same) return;
  }
  iterate_loaded_ = true;
  GF_PETSC(VecCopy(x, iterate_->global()));
  iterate_->updateGhosts();
  auto h = iterate_->readGhosted();
  forEach(grid_.ghosted(Location::cell()), [&](int i, int j, int k) {
    const GridIndex p{i, j, k};
    if (!inside(p)) return;
    const std::size_t g = ghostedIndex(p);
    point_[g] = evaluateSoil(soils_[static_cast<std::size_t>(soil_of_[g])], h(i, j, k));
  });
}

// Flux into owned cell c through its face on `axis` (`high` side), at the iterate loaded by
// loadIterate, boundary values at time t.
RichardsSolver::FaceFlux RichardsSolver::faceFlux(const ConstFieldView& h, const GridIndex& c,
                                                  int axis, bool high, double t) const {
  const FaceRule rule = face_rule_;
  const double area = grid_.cellVolume() / grid_.spacing(axis);
  const double hc = at(h, c), zc = zOf(c), head_c = hc + zc;
  const SoilPoint& pc = point_[ghostedIndex(c)];
  // K along this axis (anisotropy), of the cell and, below, of its neighbour.
  const SoilHydraulics& soil = soils_[static_cast<std::size_t>(soil_of_[ghostedIndex(c)])];
  const double ac = soil.anisotropy[static_cast<std::size_t>(axis)];
  const double kc = ac * pc.conductivity, dkc = ac * pc.dconductivity;
  FaceFlux f;
  const GridIndex nb = shifted(c, axis, high ? 1 : -1);
  if (inside(nb)) {
    const double t_over_d = area / grid_.spacing(axis);
    const double head_n = at(h, nb) + zOf(nb);
    const SoilPoint& pn = point_[ghostedIndex(nb)];
    const double an = soils_[static_cast<std::size_t>(soil_of_[ghostedIndex(nb)])]
                          .anisotropy[static_cast<std::size_t>(axis)];
    const FaceK k = faceConductivity(rule, kc, an * pn.conductivity, head_c, head_n);
    f.q = k.k * t_over_d * (head_n - head_c);
    f.k_cell = -k.k * t_over_d;
    f.k_other = k.k * t_over_d;
    f.dq_cell = f.k_cell + k.dk_a * dkc * t_over_d * (head_n - head_c);
    f.dq_other = f.k_other + k.dk_b * (an * pn.dconductivity) * t_over_d * (head_n - head_c);
    if (rotated_) addCrossFlux(h, c, &nb, axis, high, f);
    return f;
  }
  f.boundary = true;
  f.side = sideOf(axis, high, dim_);
  f.patch = patchAt(f.side, axis, c);
  const RichardsBoundaryConfig& bc =
      f.patch >= 0 ? richards_.patches[static_cast<std::size_t>(f.patch)].condition
                   : richards_.boundaries[static_cast<std::size_t>(f.side)];
  const double zf = axis == vertical_ ? grid_.faceCoordinate(axis, c[axis] + (high ? 1 : 0)) : zc;
  const double t_over_d = 2.0 * area / grid_.spacing(axis);  // half a cell to the face
  // A face held at head hb: the same flux law with the boundary value in place of a neighbour.
  const auto dirichlet = [&](double hb) {
    const double kb = ac * conductivity(soil, hb);
    const FaceK k = faceConductivity(rule, kc, kb, head_c, hb + zf);
    f.q = k.k * t_over_d * (hb + zf - head_c);
    f.k_cell = -k.k * t_over_d;
    f.dq_cell = f.k_cell + k.dk_a * dkc * t_over_d * (hb + zf - head_c);
    f.cross_count = 0;
    if (rotated_) addCrossFlux(h, c, nullptr, axis, high, f);
  };
  switch (bc.kind) {
    case Kind::NoFlow:
      break;
    case Kind::Head:
      dirichlet(bc.valueAt(t));
      break;
    case Kind::TotalHead:
      dirichlet(bc.valueAt(t) - zf);
      break;
    case Kind::Flux:
      // The mean over the substep: the volume a flux series lets in is exact however the
      // substeps fall (heads are states: taken at the end, as backward Euler does).
      f.q = bc.meanOver(t - dt_, t) * area;
      break;
    case Kind::Atmospheric: {
      // The potential flux unless the face's capacity at the ponding head or the limiting
      // suction bounds it (physics/atmospheric_boundary.hpp).
      const double potential = bc.meanOver(t - dt_, t) * area;
      dirichlet(bc.ponding_head);
      const FaceFlux ponded = f;
      dirichlet(bc.min_head);
      const FaceFlux dry = f;
      switch (atmosphericMode(potential, dry.q, ponded.q)) {
        case AtmosphericMode::Ponded:
          f = ponded;
          f.ponded = true;
          f.runoff = potential - ponded.q;
          break;
        case AtmosphericMode::Dry:
          break;  // f holds the flux at min_head
        case AtmosphericMode::Flux:
          f.q = potential;
          f.k_cell = f.dq_cell = 0.0;
          f.cross_count = 0;
          break;
      }
      break;
    }
    case Kind::Seepage: {
      const double level = bc.series.empty() ? bc.level : bc.series.at(t);
      if (zf < level) {
        dirichlet(level - zf);
        break;
      }
      // Outflow at h = 0 where the cell is saturated and the flux leaves; else no flow.
      dirichlet(0.0);
      if (hc >= 0.0 && f.q < 0.0) {
        f.seepage_active = true;
      } else {
        const int side = f.side, patch = f.patch;
        f = FaceFlux{};
        f.boundary = true;
        f.side = side;
        f.patch = patch;
      }
      break;
    }
  }
  return f;
}

RichardsSolver::TangentialGradient RichardsSolver::tangentialGradient(const ConstFieldView& h,
                                                                      const GridIndex& c,
                                                                      int axis) const {
  TangentialGradient g;
  const GridIndex up = shifted(c, axis, 1), down = shifted(c, axis, -1);
  const bool has_up = inside(up), has_down = inside(down);
  if (!has_up && !has_down) return g;
  const GridIndex& hi = has_up ? up : c;
  const GridIndex& lo = has_down ? down : c;
  const double span = grid_.spacing(axis) * ((has_up && has_down) ? 2.0 : 1.0);
  g.value = (at(h, hi) + zOf(hi) - at(h, lo) - zOf(lo)) / span;
  g.count = 2;
  g.cell = {hi, lo};
  g.weight = {1.0 / span, -1.0 / span};
  return g;
}

void RichardsSolver::addCrossFlux(const ConstFieldView& h, const GridIndex& c, const GridIndex* nb,
                                  int axis, bool high, FaceFlux& f) const {
  const int tangential = 1 - axis;  // 2-D
  const double area = grid_.cellVolume() / grid_.spacing(axis);
  const double sign = high ? 1.0 : -1.0;  // inflow through the high face is +K A ∇H · x̂_axis
  const std::size_t gc = ghostedIndex(c);
  const double xz_c = cross_factor_[static_cast<std::size_t>(soil_of_[gc])];
  const TangentialGradient g_c = tangentialGradient(h, c, tangential);
  double k_cross = xz_c * point_[gc].conductivity, dk_cell = xz_c * point_[gc].dconductivity;
  double dk_other = 0.0, gradient = g_c.value, share = 1.0;
  TangentialGradient g_n;
  if (nb) {
    const std::size_t gn = ghostedIndex(*nb);
    const double xz_n = cross_factor_[static_cast<std::size_t>(soil_of_[gn])];
    g_n = tangentialGradient(h, *nb, tangential);
    k_cross = 0.5 * (k_cross + xz_n * point_[gn].conductivity);
    dk_cell *= 0.5;
    dk_other = 0.5 * xz_n * point_[gn].dconductivity;
    gradient = 0.5 * (g_c.value + g_n.value);
    share = 0.5;
  }
  if (k_cross == 0.0 && dk_cell == 0.0 && dk_other == 0.0) return;
  f.q += sign * area * k_cross * gradient;
  f.dq_cell += sign * area * dk_cell * gradient;
  f.dq_other += sign * area * dk_other * gradient;
  // The gradients' own dependence on h: the cell and its neighbour into dq_cell / dq_other (and
  // the Picard k_ terms), the tangential neighbours as cross entries.
  const auto addWeights = [&](const TangentialGradient& g) {
    for (int w = 0; w < g.count; ++w) {
      const double dq = sign * area * k_cross * share * g.weight[static_cast<std::size_t>(w)];
      const GridIndex& cell = g.cell[static_cast<std::size_t>(w)];
      if (cell == c) {
        f.dq_cell += dq;
        f.k_cell += dq;
      } else if (nb && cell == *nb) {
        f.dq_other += dq;
        f.k_other += dq;
      } else {
        f.cross_cell[static_cast<std::size_t>(f.cross_count)] = cell;
        f.cross_dq[static_cast<std::size_t>(f.cross_count)] = dq;
        ++f.cross_count;
      }
    }
  };
  addWeights(g_c);
  if (nb) addWeights(g_n);
}

void RichardsSolver::residual(Vec x, Vec f) {
  loadIterate(x);
  const auto h = iterate_->readGhosted();
  const auto h_old = h_old_->readOwned();
  Field::Access<double> out(f, grid_.ownedCells(), false);
  const double volume = grid_.cellVolume();
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const GridIndex c{i, j, k};
    const std::size_t o = ownedIndex(c);
    const double hc = h(i, j, k), hn = h_old(i, j, k);
    if (!std::isnan(fixed_value_[o])) {
      out(i, j, k) = volume / dt_ * (hc - fixed_value_[o]);
      return;
    }
    const SoilHydraulics& soil = soils_[static_cast<std::size_t>(soil_of_[ghostedIndex(c)])];
    const SoilPoint& p = point_[ghostedIndex(c)];
    if (form_ == RichardsForm::Switching &&
        std::fabs(hc - hn) >= richards_.numerics.switch_threshold)
      mixed_[o] = 1;  // latched for the rest of the substep
    const bool mixed = mixed_[o] != 0;
    const double ss = soil.specific_storage * p.theta / soil.theta_s;
    double rate = 0.0;
    if (mixed)
      rate = (p.theta - theta_old_[o] + ss * (hc - hn)) / dt_;
    else
      rate = (p.capacity + ss) * (hc - hn) / dt_;
    double r = volume * rate;
    for (int a = 0; a < dim_; ++a)
      for (bool high : {false, true}) r -= faceFlux(h.view(), c, a, high, t_new_).q;
    out(i, j, k) = r;
  });
  for (std::size_t s = 0; s < source_cells_.size(); ++s)
    for (const GridIndex& c : source_cells_[s])
      out(c[0], c[1], c[2]) -= sourceFlow(s, at(h.view(), c)).q;
}

void RichardsSolver::jacobian(Vec x, Mat j_mat) {
  loadIterate(x);
  const auto h = iterate_->readGhosted();
  const auto h_old = h_old_->readOwned();
  const double volume = grid_.cellVolume();
  GF_PETSC(MatZeroEntries(j_mat));
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const GridIndex c{i, j, k};
    const std::size_t o = ownedIndex(c);
    MatStencil row{};
    row.i = i;
    row.j = j;
    row.k = k;
    if (!std::isnan(fixed_value_[o])) {
      const double diagonal = volume / dt_;
      GF_PETSC(MatSetValuesStencil(j_mat, 1, &row, 1, &row, &diagonal, ADD_VALUES));
      return;
    }
    const SoilHydraulics& soil = soils_[static_cast<std::size_t>(soil_of_[ghostedIndex(c)])];
    const SoilPoint& p = point_[ghostedIndex(c)];
    const double hc = h(i, j, k), hn = h_old(i, j, k);
    const bool mixed = mixed_[o] != 0;
    const double ss_sw = soil.specific_storage * p.theta / soil.theta_s;
    const double dss_sw = soil.specific_storage * p.capacity / soil.theta_s;
    double diagonal = 0.0;
    if (mixed) {
      diagonal = p.capacity + ss_sw + (newton_ ? dss_sw * (hc - hn) : 0.0);
    } else {
      diagonal = p.capacity + ss_sw;
      if (newton_) {  // d/dh of C(h) by a central difference (C' is not needed elsewhere)
        const double dh = 1e-7 * std::max(1.0, std::fabs(hc));
        const double dc =
            (moistureCapacity(soil, hc + dh) - moistureCapacity(soil, hc - dh)) / (2.0 * dh);
        diagonal += (dc + dss_sw) * (hc - hn);
      }
    }
    diagonal *= volume / dt_;
    std::array<MatStencil, 7> cols{};
    std::array<double, 7> values{};
    int count = 1;
    cols[0] = row;
    for (int a = 0; a < dim_; ++a)
      for (bool high : {false, true}) {
        const FaceFlux f = faceFlux(h.view(), c, a, high, t_new_);
        diagonal -= newton_ ? f.dq_cell : f.k_cell;
        for (int e = 0; e < f.cross_count; ++e) {  // a rotated tensor's cross entries
          const GridIndex& cell = f.cross_cell[static_cast<std::size_t>(e)];
          MatStencil col{};
          col.i = cell[0];
          col.j = cell[1];
          col.k = cell[2];
          const double value = -f.cross_dq[static_cast<std::size_t>(e)];
          GF_PETSC(MatSetValuesStencil(j_mat, 1, &row, 1, &col, &value, ADD_VALUES));
        }
        if (f.boundary) continue;
        const GridIndex nb = shifted(c, a, high ? 1 : -1);
        MatStencil col{};
        col.i = nb[0];
        col.j = nb[1];
        col.k = nb[2];
        cols[static_cast<std::size_t>(count)] = col;
        values[static_cast<std::size_t>(count)] = -(newton_ ? f.dq_other : f.k_other);
        ++count;
      }
    values[0] = diagonal;
    GF_PETSC(MatSetValuesStencil(j_mat, 1, &row, count, cols.data(), values.data(), ADD_VALUES));
  });
  // The sources' slopes (a drain's above its head; a well's rate does not depend on h).
  for (std::size_t s = 0; s < source_cells_.size(); ++s)
    for (const GridIndex& c : source_cells_[s]) {
      const double slope = -sourceFlow(s, at(h.view(), c)).dq;
      if (slope == 0.0) continue;
      MatStencil row{};
      row.i = c[0];
      row.j = c[1];
      row.k = c[2];
      GF_PETSC(MatSetValuesStencil(j_mat, 1, &row, 1, &row, &slope, ADD_VALUES));
    }
  GF_PETSC(MatAssemblyBegin(j_mat, MAT_FINAL_ASSEMBLY));
  GF_PETSC(MatAssemblyEnd(j_mat, MAT_FINAL_ASSEMBLY));
}

PetscErrorCode RichardsSolver::residualCallback(SNES, Vec x, Vec f, void* context) {
  try {
    static_cast<RichardsSolver*>(context)->residual(x, f);
  } catch (const std::exception& e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "richards residual: %s", e.what());
  }
  return 0;
}

PetscErrorCode RichardsSolver::jacobianCallback(SNES, Vec x, Mat a, Mat, void* context) {
  try {
    static_cast<RichardsSolver*>(context)->jacobian(x, a);
  } catch (const std::exception& e) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "richards jacobian: %s", e.what());
  }
  return 0;
}

}  // namespace granflow
