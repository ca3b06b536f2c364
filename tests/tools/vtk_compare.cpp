// Test tool: reads a frame written by granflow's VtkSeriesWriter (the .pvtr and its per-rank
// .vtr pieces), assembles each cell array over the whole grid, and compares two runs.
//
//   vtk_compare RUN_A RUN_B [--tolerance T]   compares the last frame of each fields.pvd
//   vtk_compare RUN_A --summary               prints each array's size, min, max and sum
//
// Exit 0 when every array matches within T (default 0: bitwise), 1 otherwise, 2 on bad input.
// Reading the files back independently also checks that the pieces tile the grid exactly.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<int> parseInts(const std::string& text) {
  std::istringstream s(text);
  std::vector<int> values;
  int v;
  while (s >> v) values.push_back(v);
  return values;
}

struct Frame {
  std::vector<int> whole;                           // point extent x0 x1 y0 y1 z0 z1
  std::map<std::string, int> components;            // array name -> components
  std::map<std::string, std::vector<double>> data;  // assembled over all cells, x fastest
  std::map<std::string, std::vector<int>> filled;   // how often each cell was written
};

int cells(const std::vector<int>& extent, int axis) {
  return std::max(1, extent[2 * axis + 1] - extent[2 * axis]);
}

void readPiece(const fs::path& path, Frame& frame) {
  const std::string text = slurp(path);
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("<Piece Extent=\"([^\"]+)\"")))
    throw std::runtime_error(path.string() + ": no Piece");
  const std::vector<int> extent = parseInts(m[1].str());
  const std::size_t appended = text.find("<AppendedData encoding=\"raw\">");
  const std::size_t start = text.find('_', appended) + 1;
  static const std::regex kArray(
      "<DataArray type=\"Float64\" Name=\"([^\"]+)\" NumberOfComponents=\"([0-9]+)\" "
      "format=\"appended\" offset=\"([0-9]+)\"");
  const std::string header = text.substr(0, appended);
  const int nx = cells(frame.whole, 0), ny = cells(frame.whole, 1);
  for (auto it = std::sregex_iterator(header.begin(), header.end(), kArray);
       it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1].str();
    if (name == "x" || name == "y" || name == "z") continue;
    const int comps = std::stoi((*it)[2].str());
    const std::size_t offset = std::stoull((*it)[3].str());
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, text.data() + start + offset, sizeof bytes);
    std::vector<double> values(bytes / sizeof(double));
    std::memcpy(values.data(), text.data() + start + offset + sizeof bytes, bytes);
    frame.components[name] = comps;
    auto& target = frame.data[name];
    auto& count = frame.filled[name];
    const std::size_t total = static_cast<std::size_t>(nx) * ny * cells(frame.whole, 2);
    target.resize(total * comps, 0.0);
    count.resize(total, 0);
    std::size_t n = 0;
    for (int k = extent[4]; k < std::max(extent[5], extent[4] + 1); ++k)
      for (int j = extent[2]; j < std::max(extent[3], extent[2] + 1); ++j)
        for (int i = extent[0]; i < extent[1]; ++i) {
          const std::size_t cell = (static_cast<std::size_t>(k) * ny + j) * nx + i;
          for (int c = 0; c < comps; ++c) target[cell * comps + c] = values.at(n++);
          ++count[cell];
        }
    if (n != values.size()) throw std::runtime_error(path.string() + ": array size mismatch");
  }
}

Frame readLastFrame(const fs::path& run) {
  const std::string pvd = slurp(run / "fields.pvd");
  std::string file;
  static const std::regex kDataSet("file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), kDataSet);
       it != std::sregex_iterator(); ++it)
    file = (*it)[1].str();
  if (file.empty()) throw std::runtime_error(run.string() + "/fields.pvd lists no frame");
  const fs::path pvtr = run / file;
  const std::string text = slurp(pvtr);
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("WholeExtent=\"([^\"]+)\"")))
    throw std::runtime_error(pvtr.string() + ": no WholeExtent");
  Frame frame;
  frame.whole = parseInts(m[1].str());
  static const std::regex kSource("Source=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kSource);
       it != std::sregex_iterator(); ++it)
    readPiece(pvtr.parent_path() / (*it)[1].str(), frame);
  for (const auto& [name, count] : frame.filled)
    for (int c : count)
      if (c != 1) throw std::runtime_error(name + ": pieces do not tile the grid exactly once");
  return frame;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 3)
      throw std::invalid_argument("usage: vtk_compare RUN_A (RUN_B [--tolerance T] | --summary)");
    const Frame a = readLastFrame(argv[1]);
    if (std::string(argv[2]) == "--summary") {
      for (const auto& [name, values] : a.data) {
        double lo = values.front(), hi = values.front(), sum = 0.0;
        for (double v : values) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          sum += v;
        }
        std::printf("%s: %zu values, min %.17g, max %.17g, sum %.17g\n", name.c_str(),
                    values.size(), lo, hi, sum);
      }
      return 0;
    }
    double tolerance = 0.0;
    if (argc >= 5 && std::string(argv[3]) == "--tolerance") tolerance = std::stod(argv[4]);
    const Frame b = readLastFrame(argv[2]);
    if (a.whole != b.whole) throw std::runtime_error("the two frames have different extents");
    bool same = a.data.size() == b.data.size();
    for (const auto& [name, values] : a.data) {
      const auto other = b.data.find(name);
      if (other == b.data.end() || other->second.size() != values.size()) {
        std::printf("%s: missing or different size\n", name.c_str());
        same = false;
        continue;
      }
      double worst = 0.0;
      for (std::size_t i = 0; i < values.size(); ++i)
        worst = std::max(worst, std::abs(values[i] - other->second[i]));
      std::printf("%s: max |difference| %.3g over %zu values\n", name.c_str(), worst,
                  values.size());
      if (!(worst <= tolerance)) same = false;
    }
    std::printf(same ? "frames match\n" : "frames DIFFER\n");
    return same ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "vtk_compare: %s\n", error.what());
    return 2;
  }
}
