#include "granflow/solvers/porous_medium.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "granflow/core/regions.hpp"
#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/numerics/porous_drag.hpp"
#include "granflow/physics/darcy_forchheimer.hpp"

namespace granflow {

namespace {

constexpr int kSamplesPerAxis = 8;  // sub-cell samples of the region fill

double permeabilityOf(const PorousRegionConfig& region, const PhasePair& phases, double gravity) {
  switch (region.given) {
    case PorousRegionConfig::Permeability::Intrinsic:
      return region.value;
    case PorousRegionConfig::Permeability::Conductivity:
      return permeabilityFromConductivity(region.value, phases.rho_heavy, phases.eta_heavy,
                                          gravity);
    case PorousRegionConfig::Permeability::GrainDiameter:
      return ergunPermeability(region.value, region.porosity);
  }
  throw std::logic_error("unknown permeability kind");
}

}  // namespace

PorousMedium::PorousMedium(const CaseConfig& config, FieldSet& fields, const PhasePair& phases)
    : config_(config), fields_(fields), grid_(fields.grid()) {
  const Vec3& g = config.physics.gravity;
  const double gravity = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  for (const PorousRegionConfig& region : config.porous.regions)
    region_permeability_.push_back(permeabilityOf(region, phases, gravity));
  fields_.add("porous_mask", Location::cell());
  fields_.add("porosity", Location::cell());
  fields_.add("permeability", Location::cell());
  // A medium set from outside may resist the flow with a porosity of its own (a loosened
  // grain skeleton, §6.3) while its pore volume stays that of `porosity`.
  if (config.porous.external) fields_.add("drag_porosity", Location::cell());
  cell_d_ = std::make_unique<Field>(grid_, Location::cell(), "drag_d");
  cell_f_ = std::make_unique<Field>(grid_, Location::cell(), "drag_f");
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    const Location face = Location::faceNormalTo(a);
    linear_[slot] = std::make_unique<Field>(grid_, face, "drag_linear");
    quadratic_[slot] = std::make_unique<Field>(grid_, face, "drag_quadratic");
    scratch_[slot] = std::make_unique<Field>(grid_, face, "drag_scratch");
    face_porosity_[slot] = std::make_unique<Field>(grid_, face, "face_porosity");
    static_linear_[slot] = std::make_unique<Field>(grid_, face, "drag_static_linear");
    static_quadratic_[slot] = std::make_unique<Field>(grid_, face, "drag_static_quadratic");
    weighted_flux_[slot] = std::make_unique<Field>(grid_, face, "porous_flux");
    weighted_beta_[slot] = std::make_unique<Field>(grid_, face, "porous_beta");
  }
  cell_porosity_ = std::make_unique<Field>(grid_, Location::cell(), "effective_porosity");
  fillFromRegions();
}

void PorousMedium::fillFromRegions() {
  const int dim = grid_.dimension();
  const auto& regions = config_.porous.regions;
  auto mask = fields_.get("porous_mask").writeOwned();
  auto porosity = fields_.get("porosity").writeOwned();
  auto permeability = fields_.get("permeability").writeOwned();
  std::vector<int> counts(regions.size());
  const int samples = dim == 3 ? kSamplesPerAxis * kSamplesPerAxis * kSamplesPerAxis
                               : kSamplesPerAxis * kSamplesPerAxis;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const std::array<int, 3> index{i, j, k};
    std::fill(counts.begin(), counts.end(), 0);
    int inside = 0;
    for (int s = 0; s < samples; ++s) {
      Vec3 p{0, 0, 0};
      int rest = s;
      for (int a = 0; a < dim; ++a) {
        const int sub = rest % kSamplesPerAxis;
        rest /= kSamplesPerAxis;
        p[a] = grid_.faceCoordinate(a, index[a]) + (sub + 0.5) / kSamplesPerAxis * grid_.spacing(a);
      }
      for (std::size_t r = regions.size(); r-- > 0;)  // the last region containing p decides
        if (regionContains(regions[r].shape, dim, p)) {
          ++counts[r];
          ++inside;
          break;
        }
    }
    const auto most = std::max_element(counts.begin(), counts.end());
    const bool any = inside > 0;
    const auto r = static_cast<std::size_t>(most - counts.begin());
    mask(i, j, k) = static_cast<double>(inside) / samples;
    porosity(i, j, k) = any ? regions[r].porosity : 1.0;
    permeability(i, j, k) = any ? region_permeability_[r] : 0.0;
  });
}

void PorousMedium::updatePorosity() {
  {
    auto mask = fields_.get("porous_mask").readOwned();
    auto porosity = fields_.get("porosity").readOwned();
    auto n = cell_porosity_->writeOwned();
    forEach(grid_.ownedCells(), [&](int i, int j, int k) {
      // m = 0: exactly 1 (no medium, the clear-fluid scheme bit for bit).
      n(i, j, k) = effectiveCellPorosity(mask(i, j, k), porosity(i, j, k));
    });
  }
  cell_porosity_->updateGhosts();
  extrapolateBoundaryGhosts(*cell_porosity_);
  auto n = cell_porosity_->readGhosted();
  for (int a = 0; a < grid_.dimension(); ++a) {
    Field& face = *face_porosity_[static_cast<std::size_t>(a)];
    {
      auto out = face.writeOwned();
      cellToFaceMean(a, grid_.cells(a), grid_.periodic(a), face.owned(), n.view(), out.view());
    }
    face.updateGhosts();
  }
}

std::array<const Field*, 3> PorousMedium::weightedFlux(const std::array<const Field*, 3>& u) {
  std::array<const Field*, 3> out{nullptr, nullptr, nullptr};
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    Field& flux = *weighted_flux_[slot];
    {
      auto q = flux.writeOwned();
      auto v = u[slot]->readOwned();
      auto n = face_porosity_[slot]->readOwned();
      forEach(flux.owned(), [&](int i, int j, int k) { q(i, j, k) = n(i, j, k) * v(i, j, k); });
    }
    flux.updateGhosts();
    out[slot] = &flux;
  }
  return out;
}

std::array<const Field*, 3> PorousMedium::weightedCoefficient(
    const std::array<const Field*, 3>& beta) {
  std::array<const Field*, 3> out{nullptr, nullptr, nullptr};
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    Field& weighted = *weighted_beta_[slot];
    {
      auto w = weighted.writeOwned();
      auto b = beta[slot]->readOwned();
      auto n = face_porosity_[slot]->readOwned();
      forEach(weighted.owned(), [&](int i, int j, int k) { w(i, j, k) = n(i, j, k) * b(i, j, k); });
    }
    out[slot] = &weighted;
  }
  return out;
}

double PorousMedium::porousCourantRate() const {
  const GhostedVelocity u(fields_);
  auto n_cell = cell_porosity_->readOwned();
  std::array<Field::Access<const double>, 3> n_face{
      face_porosity_[0]->readGhosted(),
      face_porosity_[grid_.dimension() > 1 ? 1 : 0]->readGhosted(),
      face_porosity_[grid_.dimension() > 2 ? 2 : 0]->readGhosted()};
  const int dim = grid_.dimension();
  std::array<double, 3> h{};
  std::array<std::ptrdiff_t, 3> n_up{}, u_up{};  // the high face from the low one, along a
  for (int a = 0; a < dim; ++a) {
    h[a] = grid_.spacing(a);
    n_up[a] = n_face[a].view().stride(a);
    u_up[a] = u[a].stride(a);
  }
  const IndexBox& cells = grid_.ownedCells();
  const int i0 = cells.lo[0], count = cells.size[0];
  double rate = 0.0;
  forEachRow(cells, [&](int j, int k) {
    // Pointers at the row's first cell (its low faces), stepped along the row.
    std::array<const double*, 3> n_row{}, u_row{};
    for (int a = 0; a < dim; ++a) {
      n_row[a] = n_face[a].view().pointer(i0, j, k);
      u_row[a] = u[a].pointer(i0, j, k);
    }
    const double* cell_row = n_cell.view().pointer(i0, j, k);
    for (int i = 0; i < count; ++i) {
      double sum = 0.0;
      for (int a = 0; a < dim; ++a) {
        const double *n = n_row[a] + i, *v = u_row[a] + i;
        sum += std::max(std::abs(n[0] * v[0]), std::abs(n[n_up[a]] * v[u_up[a]])) / h[a];
      }
      rate = std::max(rate, sum / cell_row[i]);
    }
  });
  return grid_.max(rate);
}

bool PorousMedium::mediumChanged() {
  bool changed = medium_snapshot_.empty();
  std::size_t at_value = 0;
  const IndexBox& owned = grid_.ownedCells();
  std::vector<std::string> names{"porous_mask", "porosity", "permeability"};
  if (fields_.has("drag_porosity")) names.push_back("drag_porosity");
  medium_snapshot_.resize(names.size() * owned.count());
  for (const std::string& name : names) {
    auto values = fields_.get(name).readOwned();
    const double* data = values.view().data();  // owned storage: x fastest, as forEach
    for (std::size_t p = 0; p < owned.count(); ++p) {
      double& kept = medium_snapshot_[at_value++];
      if (kept != data[p]) changed = true;
      kept = data[p];
    }
  }
  // Every rank recomputes when any rank's medium changed (the face means read neighbours).
  return grid_.max(changed ? 1.0 : 0.0) > 0.0;
}

void PorousMedium::updateStaticCoefficients() {
  updatePorosity();
  {
    auto mask = fields_.get("porous_mask").readOwned();
    auto porosity = fields_.get("porosity").readOwned();
    auto permeability = fields_.get("permeability").readOwned();
    const Field& drag_field =
        fields_.get(fields_.has("drag_porosity") ? "drag_porosity" : "porosity");
    auto drag_porosity = drag_field.readOwned();
    auto d = cell_d_->writeOwned();
    auto f = cell_f_->writeOwned();
    forEach(grid_.ownedCells(), [&](int i, int j, int k) {
      const double m = std::clamp(mask(i, j, k), 0.0, 1.0);
      DragCoefficients c;
      if (m > 0.0 && permeability(i, j, k) > 0.0)
        c = dragCoefficients(drag_porosity(i, j, k), permeability(i, j, k));
      // Per unit Darcy flux q = n u: m d / n = m / k and m f / n² = m 2 Fn / √k; the faces
      // multiply back by n_f and n_f² (below), so that a face half in the medium carries half
      // the medium's resistance to the flux q that crosses it.
      const double n = porosity(i, j, k);
      d(i, j, k) = m > 0.0 ? m * c.d / n : 0.0;
      f(i, j, k) = m > 0.0 ? m * c.f / (n * n) : 0.0;
    });
  }
  for (Field* cell : {cell_d_.get(), cell_f_.get()}) {
    cell->updateGhosts();
    extrapolateBoundaryGhosts(*cell);
  }
  auto d = cell_d_->readGhosted();
  auto f = cell_f_->readGhosted();
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    const IndexBox& faces = static_linear_[slot]->owned();
    auto linear = static_linear_[slot]->writeOwned();
    auto quadratic = static_quadratic_[slot]->writeOwned();
    cellToFaceMean(a, grid_.cells(a), grid_.periodic(a), faces, d.view(), linear.view());
    cellToFaceMean(a, grid_.cells(a), grid_.periodic(a), faces, f.view(), quadratic.view());
    auto n_face = face_porosity_[slot]->readOwned();
    forEach(faces, [&](int i, int j, int k) {
      const double n = n_face(i, j, k);
      linear(i, j, k) *= n;
      quadratic(i, j, k) *= 0.5 * n * n;
    });
  }
}

void PorousMedium::prepareStep(Field& viscosity) {
  const int dim = grid_.dimension();
  // The medium's own coefficients only when its fields changed since the last step.
  if (mediumChanged()) updateStaticCoefficients();
  viscosity.updateGhosts();
  extrapolateBoundaryGhosts(viscosity);
  const GhostedVelocity u(fields_);
  auto eta = viscosity.readGhosted();
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    const IndexBox& faces = linear_[slot]->owned();
    // linear ← n_f mean(m d / n) η_f, quadratic ← ½ n_f² mean(m f / n²) |uⁿ|_f.
    auto linear = linear_[slot]->writeOwned();
    auto quadratic = quadratic_[slot]->writeOwned();
    auto static_linear = static_linear_[slot]->readOwned();
    auto static_quadratic = static_quadratic_[slot]->readOwned();
    cellToFaceMean(a, grid_.cells(a), grid_.periodic(a), faces, eta.view(), linear.view());
    faceSpeed(dim, a, faces, u.views(), quadratic.view());
    // Owned face fields of one location share their layout: one flat loop.
    double *l = linear.view().data(), *q = quadratic.view().data();
    const double *l0 = static_linear.view().data(), *q0 = static_quadratic.view().data();
    for (std::size_t p = 0; p < faces.count(); ++p) {
      l[p] *= l0[p];
      q[p] *= q0[p];
    }
  }
}

void PorousMedium::applyImplicitDrag(double dt, const std::array<const Field*, 3>& face_density,
                                     const std::array<Field*, 3>& u,
                                     const std::array<Field*, 3>& beta) {
  double max_rate = 0.0;
  for (int a = 0; a < grid_.dimension(); ++a) {
    const auto slot = static_cast<std::size_t>(a);
    const IndexBox& faces = linear_[slot]->owned();
    {
      auto rate = scratch_[slot]->writeOwned();
      auto linear = linear_[slot]->readOwned();
      auto quadratic = quadratic_[slot]->readOwned();
      auto rho = face_density[slot]->readOwned();
      // Owned face fields of one location share their layout: one flat loop.
      double* r = rate.view().data();
      const double *l = linear.view().data(), *q = quadratic.view().data();
      const double* density = rho.view().data();
      for (std::size_t p = 0; p < faces.count(); ++p) {
        // a = (η d + ½ ρ |u| f)/ρ, the two parts prepared at the start of the step.
        r[p] = l[p] / density[p] + q[p];
        max_rate = std::max(max_rate, r[p]);
      }
    }
    auto rate = scratch_[slot]->readOwned();
    auto velocity = u[slot]->writeOwned();
    auto coefficient = beta[slot]->writeOwned();
    if (const Field* medium = medium_velocity_[slot]) {
      // A moving medium: u^{n+1} = (u* + Δt a Vp − β ∇p)/(1 + Δt a).
      auto vp = medium->readOwned();
      forEach(faces, [&](int i, int j, int k) {
        if (coefficient(i, j, k) != 0.0) velocity(i, j, k) += dt * rate(i, j, k) * vp(i, j, k);
      });
    }
    scaleByImplicitSink(faces, dt, rate.view(), velocity.view(), coefficient.view());
  }
  last_max_rate_ = grid_.max(max_rate);
}

}  // namespace granflow

namespace granflow {

void PorousMedium::attach(StagePipeline& pipeline) {
  if (config_.porous.held_level)
    pipeline.add("post_step", "held_level", [this](const StepContext&) { holdLevel(); });
}

void PorousMedium::holdLevel() {
  const HeldLevelConfig& held = *config_.porous.held_level;
  const int dim = grid_.dimension(), vertical = grid_.verticalAxis();
  const double h = grid_.spacing(vertical);
  Field& gamma = fields_.get("gamma");
  double added = 0.0;
  {
    auto g = gamma.writeOwned();
    auto n = cell_porosity_->readOwned();
    forEach(grid_.ownedCells(), [&](int i, int j, int k) {
      const std::array<int, 3> index{i, j, k};
      for (int a = 0; a < dim; ++a) {
        const double centre = grid_.cellCentre(a, index[a]);
        if (centre < held.min[a] || centre > held.max[a]) return;
      }
      const double low = grid_.faceCoordinate(vertical, index[vertical]);
      const double fill = std::clamp((held.level - low) / h, 0.0, 1.0);
      added += n(i, j, k) * (fill - g(i, j, k));
      g(i, j, k) = fill;
    });
  }
  held_volume_ += grid_.sum(added) * grid_.cellVolume();
}

}  // namespace granflow
