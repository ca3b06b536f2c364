#pragma once
// VTK XML output that ParaView opens: a .pvd time series of parallel rectilinear-grid frames
// (.pvtr), each made of one .vtr piece per rank holding that rank's owned cells.
//
// Layout in the run folder:   fields.pvd
//                             fields/frame_NNNNN.pvtr
//                             fields/frame_NNNNN_pRRRR.vtr      (raw appended binary, Float64)
// In 2-D the vertical axis z is written as VTK's second coordinate (Y), so ParaView's 2-D view
// shows the flow upright; vectors are written as (u_x, u_z, 0) accordingly.

#include <filesystem>
#include <string>
#include <vector>

#include "granflow/grid/grid.hpp"

namespace granflow {

// Values at this rank's owned cells, x fastest, components interleaved.
struct CellArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

class VtkSeriesWriter {
 public:
  VtkSeriesWriter(const Grid& grid, std::filesystem::path run_folder);

  // Collective. Writes frame `frame` at simulated time `time` and rewrites the .pvd index.
  void writeFrame(int frame, double time, const std::vector<CellArray>& arrays);

  // For a restart: re-reads an existing fields.pvd and keeps the frames at or before `time`.
  void resumeSeries(double time);

  std::filesystem::path seriesPath() const { return folder_ / "fields.pvd"; }

 private:
  struct Entry {
    double time;
    std::string file;  // relative to the run folder
  };
  void writePiece(const std::filesystem::path& path, const std::vector<CellArray>& arrays) const;
  void writeIndex() const;

  const Grid& grid_;
  std::filesystem::path folder_;
  std::vector<Entry> entries_;
};

}  // namespace granflow
