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

// The advisory lock a run holds on its folder for as long as it runs: an flock on
// <folder>/.granflow.lock, taken by rank 0, which writes its pid, host and start time into it.
// The kernel drops the lock when the process dies, so a lock file found unlocked was left by a
// run that did not end cleanly (killed, crashed): that is reported, not an error.
class RunFolderLock {
 public:
  // Collective. Creates `folder` if needed and takes the lock; throws InputError naming the
  // folder and the process that holds it if another live run does.
  RunFolderLock(MPI_Comm comm, const std::filesystem::path& folder);
  ~RunFolderLock();  // releases the lock and removes the lock file
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;
  // Non-empty when a stale lock of a dead run was found: who held it ("pid 123 on host, ...").
  const std::string& staleHolder() const { return stale_holder_; }
  static constexpr const char* kFileName = ".granflow.lock";

 private:
  int rank_ = 0;
  int descriptor_ = -1;
  std::filesystem::path path_;
  std::string stale_holder_;
};

// Collective. Checks, before anything is written, that `folder` may take a run, and throws
// InputError naming the folder if not:
//  - a new (or empty) folder is always fine;
//  - an existing one is an error unless `force` (only a folder that holds a granflow
//    manifest.yaml is ever emptied) or `resume` (a restart continues it).
void checkRunFolder(MPI_Comm comm, const std::filesystem::path& folder, bool force, bool resume);

// Collective, after checkRunFolder and with the folder's lock held: empties the folder when
// `force` is set (all but the lock file).
void prepareRunFolder(MPI_Comm comm, const std::filesystem::path& folder, bool force);

// The value of `key` in a run folder's manifest.yaml ("" if the file or the key is missing).
// Rank 0 reads; every rank gets the value.
std::string readManifestValue(MPI_Comm comm, const std::filesystem::path& folder,
                              const std::string& key);

// The run log: rank 0 appends time-stamped lines to run.log (flushed per line) and, when
// `echo` is set, prints them on standard output as well.
class RunLog {
 public:
  RunLog(MPI_Comm comm, const std::filesystem::path& path, bool echo);
  void info(const std::string& line);
  void warn(const std::string& line);    // also on standard error
  void error(const std::string& line);   // in run.log only: the front end prints it
  void record(const std::string& line);  // in run.log only

 private:
  void write(const std::string& tag, const std::string& line);
  int rank_ = 0;
  bool echo_ = false;
  std::ofstream out_;
};

// Monitors as CSV (time, dt, step, then one column per monitor). Each row is appended and
// flushed as it is computed, so a batch job shows its progress; a row cut short by a crash is
// dropped by the next resume().
class MonitorTable {
 public:
  MonitorTable(MPI_Comm comm, std::filesystem::path path, std::vector<std::string> columns);
  // A new run: writes the header (replacing any file).
  void start();
  // Restart: keeps the complete rows of an existing file with time <= `time` (rewritten
  // atomically), then appends.
  void resume(double time);
  void add(double time, double dt, long long step, const std::vector<double>& values);

 private:
  void open(std::ios::openmode mode);
  std::string headerLine() const;
  void resumeOnRankZero(double time);
  void appendOnRankZero(double time, double dt, long long step, const std::vector<double>& values);
  MPI_Comm comm_;
  int rank_ = 0;
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
};

// Key-value manifest written as YAML (strings are quoted).
class Manifest {
 public:
  Manifest(MPI_Comm comm, std::filesystem::path path);
  void set(const std::string& key, const std::string& value);
  void set(const std::string& key, double value);
  void set(const std::string& key, long long value);
  void set(const std::string& key, const std::vector<std::string>& values);  // a flow list
  void write() const;  // collective: rank 0 writes atomically, every rank throws if that fails
  // Rank 0 alone, for a failure path where the other ranks may not come.
  void writeOnRankZero() const;

 private:
  void setRaw(const std::string& key, std::string text);
  MPI_Comm comm_;
  int rank_ = 0;
  std::filesystem::path path_;
  std::vector<std::pair<std::string, std::string>> entries_;  // in insertion order
};

std::string isoTimestampNow();

}  // namespace granflow
