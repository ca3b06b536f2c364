#pragma once
// The run folder (runs/<case-name>/ by default) and the small text outputs that live in it:
//   case.yaml      copy of the case file        manifest.yaml  version, options, ranks, wall time
//   run.log        log of the run               monitors.csv   time series of monitors
//   fields.pvd + fields/   VTK frames           checkpoints/   HDF5 checkpoints
//   profiles/      interface profiles h(x) at the requested times

#include <mpi.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace granflow {

// Collective. Makes `folder` ready for a run:
//  - a new folder is created;
//  - an existing one is an error unless `force` (then it is emptied; only a folder that holds a
//    granflow manifest.yaml or nothing at all is ever emptied) or `resume` (a restart keeps it).
// Throws std::runtime_error naming the folder.
void prepareRunFolder(MPI_Comm comm, const std::filesystem::path& folder, bool force, bool resume);

// The run log: rank 0 appends time-stamped lines to run.log (flushed per line) and, when
// `echo` is set, prints them on standard output as well.
class RunLog {
 public:
  RunLog(MPI_Comm comm, const std::filesystem::path& path, bool echo);
  void info(const std::string& line);
  void warn(const std::string& line);  // also on standard error

 private:
  void write(const std::string& tag, const std::string& line);
  int rank_ = 0;
  bool echo_ = false;
  std::ofstream out_;
};

// Monitors as CSV (time, dt, step, then one column per monitor). Rows are kept in memory and the
// whole file is rewritten atomically by flush(), so it is never half-written.
class MonitorTable {
 public:
  MonitorTable(MPI_Comm comm, std::filesystem::path path, std::vector<std::string> columns);
  void add(double time, double dt, long long step, const std::vector<double>& values);
  void flush() const;
  // Restart: keeps the rows of an existing file with time <= `time`.
  void resume(double time);

 private:
  int rank_ = 0;
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::vector<std::string> rows_;
};

// Key-value manifest written as YAML (strings are quoted).
class Manifest {
 public:
  Manifest(MPI_Comm comm, std::filesystem::path path);
  void set(const std::string& key, const std::string& value);
  void set(const std::string& key, double value);
  void set(const std::string& key, long long value);
  void write() const;  // rank 0, atomic

 private:
  void setRaw(const std::string& key, std::string text);
  int rank_ = 0;
  std::filesystem::path path_;
  std::vector<std::pair<std::string, std::string>> entries_;  // in insertion order
};

std::string isoTimestampNow();

}  // namespace granflow
