// Validation tool: compares a water dam-break run (monitors.csv with `front` and
// `residual_height` columns) with Martin & Moyce (1952), Tables 2 and 6
// (../shared/reference/dambreak/).
//
//   dambreak_compare RUN_FOLDER REFERENCE_FOLDER COLUMN_WIDTH [--shift S]
//
// Front: T = t sqrt(2g/a), Z = x_front / a; the simulated T is shifted by +S (default 0.175, the
// customary allowance for the experiment's non-instantaneous release) and interpolated at each
// tabulated T >= 0.4 within the run; prints the mean |ΔZ|/Z. Residual height: τ = t sqrt(g/a),
// H = h / (2a), compared unshifted at each tabulated τ ≤ 3 within the run; prints max |ΔH|.
// The last line is machine-readable: "front_error_percent E residual_height_max_error R".

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == name) return c;
    throw std::runtime_error("no column '" + name + "'");
  }
};

Table readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  Table table;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (table.columns.empty()) {
      table.columns = cells;
      continue;
    }
    std::vector<double> row;
    // strtod, not stod: a subnormal value (a gamma_min of 1e-320) is valid data, not an error.
    for (const auto& c : cells) row.push_back(std::strtod(c.c_str(), nullptr));
    table.rows.push_back(row);
  }
  return table;
}

// Linear interpolation of y(x) from the table columns; NaN outside.
double interpolate(const Table& t, std::size_t cx, std::size_t cy, double x) {
  for (std::size_t r = 0; r + 1 < t.rows.size(); ++r) {
    const double x0 = t.rows[r][cx], x1 = t.rows[r + 1][cx];
    if (x0 <= x && x <= x1 && x1 > x0)
      return t.rows[r][cy] + (t.rows[r + 1][cy] - t.rows[r][cy]) * (x - x0) / (x1 - x0);
  }
  return std::nan("");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 4)
      throw std::invalid_argument("usage: dambreak_compare RUN REFERENCE_DIR WIDTH [--shift S]");
    const std::string run = argv[1], reference = argv[2];
    const double a = std::stod(argv[3]), g = 9.81;
    const double shift =
        (argc >= 6 && std::string(argv[4]) == "--shift") ? std::stod(argv[5]) : 0.175;
    const Table sim = readCsv(run + "/monitors.csv");
    const std::size_t ct = sim.column("time"), cf = sim.column("front"),
                      ch = sim.column("residual_height");
    const Table front = readCsv(reference + "/martin_moyce_1952_n2eq2_front.csv");
    const Table height = readCsv(reference + "/martin_moyce_1952_n2eq2_height.csv");

    double sum = 0.0;
    int count = 0;
    for (const auto& row : front.rows) {
      const double T = row[0], Z = row[1];
      if (T < 0.4) continue;
      const double t = (T - shift) / std::sqrt(2 * g / a);
      const double x = interpolate(sim, ct, cf, t);
      if (std::isnan(x)) continue;
      const double error = std::abs(x / a - Z) / Z;
      std::printf("T %.2f  Z ref %.2f  sim %.3f  |dZ|/Z %.1f%%\n", T, Z, x / a, 100 * error);
      sum += error;
      ++count;
    }
    double worst_height = 0.0;
    for (const auto& row : height.rows) {
      const double tau = row[0], H = row[1];
      if (tau > 3.0) continue;
      const double h = interpolate(sim, ct, ch, tau / std::sqrt(g / a));
      if (std::isnan(h)) continue;
      const double error = std::abs(h / (2 * a) - H);
      std::printf("tau %.2f  H ref %.2f  sim %.3f  |dH| %.3f\n", tau, H, h / (2 * a), error);
      worst_height = std::max(worst_height, error);
    }
    if (count == 0) throw std::runtime_error("the run covers none of Table 2");
    std::printf("front_error_percent %.2f residual_height_max_error %.4f (shift %.3f, %d points)\n",
                100 * sum / count, worst_height, shift, count);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dambreak_compare: %s\n", e.what());
    return 2;
  }
}
