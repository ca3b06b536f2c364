// Validation tool: compares a water dam-break run (monitors.csv with `front` and
// `residual_height` columns) with Martin & Moyce (1952) (../shared/reference/dambreak/).
//
//   dambreak_compare RUN_FOLDER REFERENCE_FOLDER COLUMN_WIDTH [--n2 N] [--shift S]
//
// --n2: the column's aspect n^2 = height / width (default 2: the column of height 2a). The
// tables for n^2 = N are REFERENCE_FOLDER/martin_moyce_1952_n2eq<N>_front.csv and
// ..._n2eq<N>_height.csv (N as printed by %g: 1, 2, 0.5); a missing table is an error naming it.
// ../shared/reference/dambreak/ holds n^2 = 2 only (Table 2, front; Table 6, residual height);
// there are no n^2 = 1 tables there, so --n2 1 fails until they are added.
//
// Front: T = t sqrt(2g/a), Z = x_front / a; the simulated T is shifted by +S (default 0.175, the
// customary allowance for the experiment's non-instantaneous release) and interpolated at each
// tabulated T >= 0.4 within the run; prints the mean |ΔZ|/Z. Residual height: τ = t sqrt(g/a),
// H = h / (n^2 a) (the initial column height), compared unshifted at each tabulated τ ≤ 3 within
// the run; prints max |ΔH|. These are the n^2 = 2 tables' scalings; tables added for another
// n^2 must use the same ones (T and τ on the width a, H on the column height).
// The last line is machine-readable: "front_error_percent E residual_height_max_error R".

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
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

// A command-line number: all of the text must parse (stod would take "2x" as 2).
double number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument(what + " " + text + ": not a number");
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const char* usage = "usage: dambreak_compare RUN REFERENCE_DIR WIDTH [--n2 N] [--shift S]";
    if (argc < 4) throw std::invalid_argument(usage);
    const std::string run = argv[1], reference = argv[2];
    const double a = number(argv[3], "WIDTH"), g = 9.81;
    double shift = 0.175, n2 = 2.0;
    for (int i = 4; i < argc; i += 2) {
      const std::string option = argv[i];
      if (option != "--shift" && option != "--n2")
        throw std::invalid_argument("unknown option " + option + "; " + usage);
      if (i + 1 >= argc) throw std::invalid_argument(option + " needs a value");
      (option == "--shift" ? shift : n2) = number(argv[i + 1], option);
    }
    if (!(a > 0)) throw std::invalid_argument("WIDTH must be > 0");
    if (!(n2 > 0)) throw std::invalid_argument("--n2 must be > 0");
    char n2_name[32];
    std::snprintf(n2_name, sizeof n2_name, "%g", n2);
    const std::string tables = reference + "/martin_moyce_1952_n2eq" + n2_name;
    for (const char* kind : {"_front.csv", "_height.csv"})
      if (!std::ifstream(tables + kind))
        throw std::runtime_error("no Martin & Moyce table for n^2 = " + std::string(n2_name) +
                                 ": " + tables + kind + " is missing");
    const Table sim = readCsv(run + "/monitors.csv");
    const std::size_t ct = sim.column("time"), cf = sim.column("front"),
                      ch = sim.column("residual_height");
    const Table front = readCsv(tables + "_front.csv");
    const Table height = readCsv(tables + "_height.csv");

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
      const double error = std::abs(h / (n2 * a) - H);
      std::printf("tau %.2f  H ref %.2f  sim %.3f  |dH| %.3f\n", tau, H, h / (n2 * a), error);
      worst_height = std::max(worst_height, error);
    }
    if (count == 0) throw std::runtime_error("the run covers none of Table 2");
    std::printf(
        "front_error_percent %.2f residual_height_max_error %.4f (n2 %g, shift %.3f, %d points)\n",
        100 * sum / count, worst_height, n2, shift, count);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dambreak_compare: %s\n", e.what());
    return 2;
  }
}
