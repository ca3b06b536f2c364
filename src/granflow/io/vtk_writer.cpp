#include "granflow/io/vtk_writer.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/collective_write.hpp"

namespace granflow {
namespace {

std::string frameName(int frame) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "frame_%05d", frame);
  return buffer;
}

std::string pieceName(int frame, int rank) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "frame_%05d_p%04d.vtr", frame, rank);
  return buffer;
}

// VTK extent "x0 x1 y0 y1 z0 z1" in points of a box of cells; 2-D grids get a flat third axis.
std::string extentOf(const IndexBox& cells, int dimension) {
  std::ostringstream s;
  for (int a = 0; a < 3; ++a) {
    if (a > 0) s << ' ';
    if (a < dimension)
      s << cells.lo[a] << ' ' << cells.hi(a);
    else
      s << "0 0";
  }
  return s.str();
}

std::string timeText(double t) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", t);
  return buffer;
}

void appendBlock(std::string& blob, const std::vector<double>& data) {
  const std::uint64_t bytes = data.size() * sizeof(double);
  blob.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
  blob.append(reinterpret_cast<const char*>(data.data()), bytes);
}

}  // namespace

VtkSeriesWriter::VtkSeriesWriter(const Grid& grid, std::filesystem::path run_folder)
    : grid_(grid), folder_(std::move(run_folder)) {}

void VtkSeriesWriter::writePiece(const std::filesystem::path& path,
                                 const std::vector<CellArray>& arrays) const {
  const IndexBox& cells = grid_.ownedCells();
  const int dim = grid_.dimension();
  std::ostringstream xml;
  std::string blob;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <RectilinearGrid WholeExtent=\"" << extentOf(cells, dim) << "\">\n"
      << "    <Piece Extent=\"" << extentOf(cells, dim) << "\">\n      <CellData>\n";
  auto declare = [&](const std::string& name, int components, const std::vector<double>& data) {
    xml << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\""
        << components << "\" format=\"appended\" offset=\"" << blob.size() << "\"/>\n";
    appendBlock(blob, data);
  };
  for (const CellArray& array : arrays) {
    if (array.values.size() != cells.count() * static_cast<std::size_t>(array.components))
      throw std::logic_error("VTK array " + array.name + " does not match the owned cells");
    declare(array.name, array.components, array.values);
  }
  xml << "      </CellData>\n      <Coordinates>\n";
  static const char* kAxisNames[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> points;
    if (a < dim)
      for (int i = cells.lo[a]; i <= cells.hi(a); ++i) points.push_back(grid_.faceCoordinate(a, i));
    else
      points.push_back(0.0);
    xml << "        <DataArray type=\"Float64\" Name=\"" << kAxisNames[a]
        << "\" NumberOfComponents=\"1\" format=\"appended\" offset=\"" << blob.size() << "\"/>\n";
    appendBlock(blob, points);
  }
  xml << "      </Coordinates>\n    </Piece>\n  </RectilinearGrid>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";
  std::string content = xml.str();
  content += blob;
  content += "\n  </AppendedData>\n</VTKFile>\n";
  writeFileAtomically(path, content);
}

void VtkSeriesWriter::writeFrame(int frame, double time, const std::vector<CellArray>& arrays) {
  const auto fields_dir = folder_ / "fields";
  if (grid_.rank() == 0) std::filesystem::create_directories(fields_dir);
  MPI_Barrier(grid_.comm());
  collectively(grid_.comm(),
               [&] { writePiece(fields_dir / pieceName(frame, grid_.rank()), arrays); });

  // Rank 0 needs every piece's extent for the .pvtr.
  const IndexBox& mine = grid_.ownedCells();
  int local[6] = {mine.lo[0], mine.lo[1], mine.lo[2], mine.size[0], mine.size[1], mine.size[2]};
  std::vector<int> all(6 * static_cast<std::size_t>(grid_.ranks()));
  MPI_Gather(local, 6, MPI_INT, all.data(), 6, MPI_INT, 0, grid_.comm());
  collectively(grid_.comm(), [&] {
    if (grid_.rank() != 0) return;
    const int dim = grid_.dimension();
    IndexBox whole;
    for (int a = 0; a < dim; ++a) whole.size[a] = grid_.cells(a);
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PRectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n"
        << "  <PRectilinearGrid WholeExtent=\"" << extentOf(whole, dim) << "\" GhostLevel=\"0\">\n"
        << "    <PCellData>\n";
    for (const CellArray& array : arrays)
      xml << "      <PDataArray type=\"Float64\" Name=\"" << array.name
          << "\" NumberOfComponents=\"" << array.components << "\"/>\n";
    xml << "    </PCellData>\n    <PCoordinates>\n";
    for (const char* axis : {"x", "y", "z"})
      xml << "      <PDataArray type=\"Float64\" Name=\"" << axis << "\"/>\n";
    xml << "    </PCoordinates>\n";
    for (int r = 0; r < grid_.ranks(); ++r) {
      IndexBox piece;
      for (int a = 0; a < 3; ++a) {
        piece.lo[a] = all[6 * r + a];
        piece.size[a] = all[6 * r + 3 + a];
      }
      xml << "    <Piece Extent=\"" << extentOf(piece, dim) << "\" Source=\"" << pieceName(frame, r)
          << "\"/>\n";
    }
    xml << "  </PRectilinearGrid>\n</VTKFile>\n";
    const std::string file = "fields/" + frameName(frame) + ".pvtr";
    writeFileAtomically(folder_ / file, xml.str());
    std::erase_if(entries_, [&](const Entry& e) { return e.file == file || e.time >= time; });
    entries_.push_back({time, file});
    writeIndex();
  });
}

void VtkSeriesWriter::writeIndex() const {
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  for (const Entry& e : entries_)
    xml << "    <DataSet timestep=\"" << timeText(e.time) << "\" part=\"0\" file=\"" << e.file
        << "\"/>\n";
  xml << "  </Collection>\n</VTKFile>\n";
  writeFileAtomically(seriesPath(), xml.str());
}

void VtkSeriesWriter::resumeSeries(double time) {
  entries_.clear();
  if (grid_.rank() != 0 || !std::filesystem::exists(seriesPath())) return;
  const std::string text = readFile(seriesPath());
  static const std::regex kDataSet("timestep=\"([^\"]+)\"[^>]*file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kDataSet);
       it != std::sregex_iterator(); ++it) {
    const double t = std::stod((*it)[1].str());
    if (t <= time) entries_.push_back({t, (*it)[2].str()});
  }
}

}  // namespace granflow
