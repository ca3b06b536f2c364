// RichardsSolver's outputs (richards.hpp): the diagnostic fields (θ, S_w, K, total head, Darcy
// flux), the mass balance, the monitors it offers (one table) and the profiles, whose numbers it
// hands to io/profile_writer.hpp.

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "granflow/io/profile_writer.hpp"
#include "granflow/solvers/richards.hpp"
#include "granflow/util/text.hpp"

namespace granflow {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

// ---- diagnostics and outputs -----------------------------------------------------------------

void RichardsSolver::updateDiagnostics() {
  loadIterate(h_->global());
  const auto h = iterate_->readGhosted();
  auto theta = fields_.get("theta").writeOwned();
  auto sat = fields_.get("saturation").writeOwned();
  auto kfield = fields_.get("conductivity").writeOwned();
  auto total = fields_.get("total_head").writeOwned();
  std::vector<Field::Access<double>> flux;
  for (int a = 0; a < dim_; ++a)
    flux.push_back(
        fields_.get(std::string("darcy_flux_") + (a == vertical_ ? "z" : (a == 0 ? "x" : "y")))
            .writeOwned());
  const double t = t_new_;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const GridIndex c{i, j, k};
    const std::size_t g = ghostedIndex(c);
    const SoilHydraulics& soil = soils_[static_cast<std::size_t>(soil_of_[g])];
    theta(i, j, k) = point_[g].theta;
    sat(i, j, k) = point_[g].theta / soil.theta_s;
    kfield(i, j, k) = point_[g].conductivity;
    total(i, j, k) = h(i, j, k) + zOf(c);
    for (int a = 0; a < dim_; ++a) {
      const double area = grid_.cellVolume() / grid_.spacing(a);
      // Flux along +axis: inflow through the low face, outflow through the high face.
      const double low = faceFlux(h.view(), c, a, false, t).q,
                   high = -faceFlux(h.view(), c, a, true, t).q;
      flux[static_cast<std::size_t>(a)](i, j, k) = 0.5 * (low + high) / area;
    }
  });
}

double RichardsSolver::massBalanceRatio() const {
  if (total_.net_inflow == 0.0) return total_.storage_change == 0.0 ? 1.0 : kNaN;
  return total_.storage_change / total_.net_inflow;
}

std::vector<std::string> RichardsSolver::boundaryNames() const {
  std::vector<std::string> names(std::begin(kRichardsSideNames), std::end(kRichardsSideNames));
  for (const BoundaryPatchConfig& patch : richards_.patches) names.push_back(patch.name);
  for (const RichardsSourceConfig& source : richards_.sources) names.push_back(source.name);
  return names;
}

// The sides and the sources (patches are parts of sides: counted there).
double RichardsSolver::balanceResidual() const {
  double terms = total_.source_volume;
  for (std::size_t side = 0; side < 6; ++side)
    terms += total_.inflow_volume[side] - total_.outflow_volume[side];
  for (std::size_t s = 0; s < richards_.sources.size(); ++s)
    terms +=
        total_.inflow_volume[sourceBalanceIndex(s)] - total_.outflow_volume[sourceBalanceIndex(s)];
  return total_.storage_change - terms;
}

double RichardsSolver::waterVolume() const {
  const auto theta = fields_.get("theta").readOwned();
  double sum = 0.0;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) { sum += theta(i, j, k); });
  return grid_.sum(sum) * grid_.cellVolume();
}

double RichardsSolver::exitPoint() const {
  const_cast<RichardsSolver*>(this)->loadIterate(h_->global());
  const auto h = iterate_->readGhosted();
  double top = -std::numeric_limits<double>::infinity();
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const GridIndex c{i, j, k};
    for (int a = 0; a < dim_; ++a) {
      if (a == vertical_) continue;
      for (bool high : {false, true})
        if (faceFlux(h.view(), c, a, high, t_new_).seepage_active)
          top = std::max(top, grid_.faceCoordinate(vertical_, c[vertical_] + 1));
    }
  });
  top = grid_.max(top);
  return std::isfinite(top) ? top : kNaN;
}

double RichardsSolver::exitHeight() const {
  const_cast<RichardsSolver*>(this)->loadIterate(h_->global());
  const auto h = iterate_->readGhosted();
  const double dz = grid_.spacing(vertical_);
  double top = -std::numeric_limits<double>::infinity();
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const GridIndex c{i, j, k};
    for (int a = 0; a < dim_; ++a) {
      if (a == vertical_) continue;
      for (bool high : {false, true}) {
        if (!faceFlux(h.view(), c, a, high, t_new_).seepage_active) continue;
        const GridIndex above = shifted(c, vertical_, 1);
        std::optional<double> h_above;
        if (inside(above)) {
          if (faceFlux(h.view(), above, a, high, t_new_).seepage_active) continue;  // not the top
          h_above = at(h.view(), above);
        }
        top = std::max(top, seepageExitHeight(zOf(c), dz, h(i, j, k), h_above));
      }
    }
  });
  top = grid_.max(top);
  return std::isfinite(top) ? top : kNaN;
}

double seepageExitHeight(double z_s, double dz, double h_s, std::optional<double> h_above) {
  if (!h_above) return z_s + std::min(h_s, 0.5 * dz);
  if (*h_above >= 0.0) return z_s + dz;
  return z_s + h_s / (h_s - *h_above) * dz;
}

// The monitors this solver offers (output.monitors), each a function of its state; some are
// collective (water_volume, exit_point), so every rank asks for the same names.
std::span<const RichardsSolver::MonitorEntry> RichardsSolver::monitorTable() {
  static constexpr MonitorEntry kMonitors[] = {
      {"mass_balance", [](const RichardsSolver& s) { return s.massBalanceRatio(); }},
      {"mass_balance_step",
       [](const RichardsSolver& s) {
         return s.last_step_.net_inflow != 0.0
                    ? s.last_step_.storage_change / s.last_step_.net_inflow
                    : 1.0;
       }},
      {"mass_balance_error",
       [](const RichardsSolver& s) {
         return s.total_.gross_exchange > 0.0
                    ? std::fabs(s.total_.storage_change - s.total_.net_inflow) /
                          s.total_.gross_exchange
                    : 0.0;
       }},
      {"water_volume", [](const RichardsSolver& s) { return s.waterVolume(); }},
      {"net_inflow", [](const RichardsSolver& s) { return s.total_.net_inflow; }},
      {"storage_change", [](const RichardsSolver& s) { return s.total_.storage_change; }},
      {"source_volume", [](const RichardsSolver& s) { return s.total_.source_volume; }},
      {"balance_residual", [](const RichardsSolver& s) { return s.balanceResidual(); }},
      {"ponded_faces",
       [](const RichardsSolver& s) { return static_cast<double>(s.ponded_faces_); }},
      {"runoff", [](const RichardsSolver& s) { return s.runoff_; }},
      {"seepage_outflow", [](const RichardsSolver& s) { return s.seepage_outflow_; }},
      {"exit_point", [](const RichardsSolver& s) { return s.exitPoint(); }},
      {"exit_height", [](const RichardsSolver& s) { return s.exitHeight(); }},
      {"nonlinear_iterations",
       [](const RichardsSolver& s) { return static_cast<double>(s.step_nonlinear_); }},
      {"linear_iterations",
       [](const RichardsSolver& s) { return static_cast<double>(s.step_linear_); }},
      {"substeps", [](const RichardsSolver& s) { return static_cast<double>(s.step_substeps_); }},
      {"rejected_steps",
       [](const RichardsSolver& s) { return static_cast<double>(s.rejected_total_); }},
      {"mixed_form_cells",
       [](const RichardsSolver& s) { return static_cast<double>(s.mixed_cells_); }},
  };
  return kMonitors;
}

std::vector<std::string> RichardsSolver::monitorNames() {
  std::vector<std::string> names;
  for (const MonitorEntry& entry : monitorTable()) names.emplace_back(entry.name);
  return names;
}

std::optional<double> RichardsSolver::monitor(const std::string& name) const {
  for (const MonitorEntry& entry : monitorTable())
    if (entry.name == name) return entry.value(*this);
  const std::optional<BoundaryFlowMonitor> flow = boundaryFlowMonitor(name);
  if (!flow) return std::nullopt;
  const std::vector<std::string> names = boundaryNames();
  const auto found = std::find(names.begin(), names.end(), flow->boundary);
  if (found == names.end()) return std::nullopt;
  const auto b = static_cast<std::size_t>(found - names.begin());
  if (flow->cumulative) return flow->outflow ? total_.outflow_volume[b] : total_.inflow_volume[b];
  return flow->outflow ? outflow_rate_[b] : inflow_rate_[b];
}

// Every cell's value on rank 0, in natural order (x fastest); small problems only.
std::vector<double> RichardsSolver::gatherCells(const Field& field) const {
  const auto n0 = static_cast<std::size_t>(grid_.cells(0));
  const auto n1 = static_cast<std::size_t>(grid_.cells(1));
  std::vector<double> local(static_cast<std::size_t>(grid_.totalCells()), 0.0), all;
  const auto values = field.readOwned();
  forEach(field.owned(), [&](int i, int j, int k) {
    local[(static_cast<std::size_t>(k) * n1 + static_cast<std::size_t>(j)) * n0 +
          static_cast<std::size_t>(i)] = values(i, j, k);
  });
  all.resize(local.size());
  MPI_Allreduce(local.data(), all.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM,
                grid_.comm());
  return all;
}

std::vector<double> RichardsSolver::columnHeads(const std::array<double, 2>& at) const {
  const std::vector<double> h = gatherCells(*h_);
  std::array<int, 2> column{0, 0};
  for (int a = 0; a + 1 < dim_; ++a)
    column[static_cast<std::size_t>(a)] =
        std::clamp(static_cast<int>(std::floor((at[static_cast<std::size_t>(a)] - grid_.origin(a)) /
                                               grid_.spacing(a))),
                   0, grid_.cells(a) - 1);
  std::vector<double> result;
  for (int v = 0; v < grid_.cells(vertical_); ++v) {
    GridIndex p{column[0], column[1], 0};
    if (dim_ == 2)
      p = {column[0], v, 0};
    else
      p[2] = v;
    result.push_back(h[(static_cast<std::size_t>(p[2]) * static_cast<std::size_t>(grid_.cells(1)) +
                        static_cast<std::size_t>(p[1])) *
                           static_cast<std::size_t>(grid_.cells(0)) +
                       static_cast<std::size_t>(p[0])]);
  }
  return result;
}

bool RichardsSolver::writeProfile(double time, const std::filesystem::path& folder) {
  const std::vector<double> h = gatherCells(*h_);
  const std::vector<double> theta = gatherCells(fields_.get("theta"));
  const std::vector<double> sat = gatherCells(fields_.get("saturation"));
  const std::vector<double> k = gatherCells(fields_.get("conductivity"));
  if (grid_.rank() != 0) return true;
  const int n0 = grid_.cells(0), n1 = grid_.cells(1);
  const int nv = grid_.cells(vertical_);
  const int ny = dim_ == 3 ? grid_.cells(1) : 1;
  const auto index = [&](int i, int y, int v) {
    const int j = dim_ == 2 ? v : y, kk = dim_ == 2 ? 0 : v;
    return (static_cast<std::size_t>(kk) * static_cast<std::size_t>(n1) +
            static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(n0) +
           static_cast<std::size_t>(i);
  };
  for (const ProfileLineConfig& profile : richards_.profiles) {
    const int i = std::clamp(
        static_cast<int>(std::floor((profile.at[0] - grid_.origin(0)) / grid_.spacing(0))), 0,
        n0 - 1);
    const int y = dim_ == 3 ? std::clamp(static_cast<int>(std::floor(
                                             (profile.at[1] - grid_.origin(1)) / grid_.spacing(1))),
                                         0, ny - 1)
                            : 0;
    std::vector<ProfileColumn> columns{
        {"z", {}}, {"h", {}}, {"theta", {}}, {"saturation", {}}, {"conductivity", {}}};
    for (int v = 0; v < nv; ++v) {
      const std::size_t c = index(i, y, v);
      const double row[] = {grid_.cellCentre(vertical_, v), h[c], theta[c], sat[c], k[c]};
      for (std::size_t n = 0; n < columns.size(); ++n) columns[n].values.push_back(row[n]);
    }
    writeProfileCsv(profilePath(folder, profile.name, time),
                    profile.name + " at t = " + formatShort(time) +
                        " s (cell column through x = " + formatShort(grid_.cellCentre(0, i)) + ")",
                    columns);
  }
  if (!richards_.phreatic_surface) return true;
  // The h = 0 surface: in each column, the highest crossing from h >= 0 below to h < 0 above,
  // linear between cell centres (hydrostatic extrapolation above a saturated top cell).
  std::vector<ProfileColumn> surface{{"x", {}}};
  if (dim_ == 3) surface.push_back({"y", {}});
  surface.push_back({"z", {}});
  const double top = grid_.origin(vertical_) + grid_.cells(vertical_) * grid_.spacing(vertical_);
  for (int y = 0; y < ny; ++y)
    for (int i = 0; i < n0; ++i) {
      double z = kNaN;
      for (int v = nv - 1; v >= 0; --v) {
        const double hv = h[index(i, y, v)];
        if (hv < 0.0) continue;
        const double zc = grid_.cellCentre(vertical_, v);
        if (v == nv - 1) {
          z = std::min(zc + hv, top);
        } else {
          const double above = h[index(i, y, v + 1)];
          z = zc + hv / (hv - above) * grid_.spacing(vertical_);
        }
        break;
      }
      if (std::isnan(z)) continue;
      surface.front().values.push_back(grid_.cellCentre(0, i));
      if (dim_ == 3) surface[1].values.push_back(grid_.cellCentre(1, y));
      surface.back().values.push_back(z);
    }
  writeProfileCsv(profilePath(folder, "phreatic", time),
                  "phreatic surface (h = 0) at t = " + formatShort(time) + " s", surface);
  return true;
}

double firstCrossing(const std::vector<std::pair<double, double>>& profile, double level) {
  for (std::size_t i = 1; i < profile.size(); ++i) {
    const auto [d0, v0] = profile[i - 1];
    const auto [d1, v1] = profile[i];
    if (v1 < level && level <= v0) return d0 + (level - v0) / (v1 - v0) * (d1 - d0);
  }
  return kNaN;
}

}  // namespace granflow
