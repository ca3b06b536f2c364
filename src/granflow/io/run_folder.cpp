#include "granflow/io/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/collective_write.hpp"
#include "granflow/util/input_error.hpp"

namespace granflow {
namespace fs = std::filesystem;

namespace {

// Rank 0 decides; everyone gets the same verdict (an empty string means success).
std::string checkOnRankZero(const fs::path& folder, bool force, bool resume) {
  std::error_code ec;
  if (!fs::exists(folder, ec)) return "";
  if (!fs::is_directory(folder, ec)) return folder.string() + " exists and is not a folder";
  if (resume || fs::is_empty(folder, ec)) return "";
  if (!force)
    return "run folder " + folder.string() +
           " already exists; use --force to overwrite it or --output to choose another";
  if (!fs::exists(folder / "manifest.yaml"))
    return "refusing to empty " + folder.string() +
           " with --force: it is not a granflow run folder (no manifest.yaml)";
  return "";
}

std::string emptyOnRankZero(const fs::path& folder) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.path().filename() != RunFolderLock::kFileName) fs::remove_all(entry.path(), ec);
  if (ec) return "cannot empty " + folder.string() + ": " + ec.message();
  return "";
}

// Rank 0's `text`, on every rank.
std::string fromRankZero(MPI_Comm comm, std::string text) {
  int length = static_cast<int>(text.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, comm);
  text.resize(static_cast<std::size_t>(length));
  MPI_Bcast(text.data(), length, MPI_CHAR, 0, comm);
  return text;
}

// Rank 0's verdict, thrown as InputError on every rank if it is not empty.
void agree(MPI_Comm comm, const std::string& verdict) {
  const std::string agreed = fromRankZero(comm, verdict);
  if (!agreed.empty()) throw InputError(agreed);
}

// Opens `path` (creating it) and takes its flock: the descriptor, or -1 when another process
// holds the lock (or `problem` says why not). `holder` gets what the file says of its holder.
// The holder may unlink the file between our open and our lock; the lock is then on a file
// nobody else looks at, so it is taken again on the file now at `path`.
int openLocked(const fs::path& path, std::string& holder, std::string& problem) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      problem = "cannot create the lock file " + path.string() + ": " + std::strerror(errno);
      return -1;
    }
    char buffer[256] = {};
    const ssize_t got = ::pread(fd, buffer, sizeof buffer - 1, 0);
    holder.assign(buffer, got > 0 ? static_cast<std::size_t>(got) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      return -1;
    }
    struct stat locked {
    }, named{};
    if (::fstat(fd, &locked) == 0 && ::stat(path.c_str(), &named) == 0 &&
        locked.st_ino == named.st_ino)
      return fd;
    ::close(fd);
  }
  problem = "cannot lock " + path.string() + ": it keeps being replaced";
  return -1;
}

int rankOf(MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string formatNumber(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace

void checkRunFolder(MPI_Comm comm, const fs::path& folder, bool force, bool resume) {
  agree(comm, rankOf(comm) == 0 ? checkOnRankZero(folder, force, resume) : "");
}

void prepareRunFolder(MPI_Comm comm, const fs::path& folder, bool force) {
  if (force) agree(comm, rankOf(comm) == 0 ? emptyOnRankZero(folder) : "");
}

std::string readManifestValue(MPI_Comm comm, const fs::path& folder, const std::string& key) {
  std::string value;
  if (rankOf(comm) == 0 && fs::is_regular_file(folder / "manifest.yaml")) {
    std::istringstream text(readFile(folder / "manifest.yaml"));
    std::string line;
    while (std::getline(text, line))
      if (line.rfind(key + ": ", 0) == 0) {
        value = line.substr(key.size() + 2);
        if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
          value = value.substr(1, value.size() - 2);
      }
  }
  return fromRankZero(comm, value);
}

RunFolderLock::RunFolderLock(MPI_Comm comm, const fs::path& folder)
    : rank_(rankOf(comm)), path_(folder / kFileName) {
  std::string verdict;
  if (rank_ == 0) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) verdict = "cannot create run folder " + folder.string() + ": " + ec.message();
    std::string holder;
    if (verdict.empty()) descriptor_ = openLocked(path_, holder, verdict);
    if (descriptor_ >= 0) {
      stale_holder_ = holder;  // a lock file nobody held: its run died without cleaning up
      char host[128] = {};
      gethostname(host, sizeof host - 1);
      const std::string me = "pid " + std::to_string(::getpid()) + " on " + host + ", started " +
                             isoTimestampNow() + "\n";
      if (::ftruncate(descriptor_, 0) != 0 ||
          ::pwrite(descriptor_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size()))
        verdict = "cannot write the lock file " + path_.string() + ": " + std::strerror(errno);
    } else if (verdict.empty()) {
      verdict = "run folder " + folder.string() + " is in use by another run (" +
                (holder.empty() ? "holder unknown" : holder) +
                "); wait for it to end or choose another folder with --output";
    }
  }
  agree(comm, verdict);
  stale_holder_ = fromRankZero(comm, stale_holder_);
}

RunFolderLock::~RunFolderLock() {
  if (descriptor_ < 0) return;
  std::error_code ignored;
  fs::remove(path_, ignored);  // before the unlock, so no other run's fresh lock is removed
  ::flock(descriptor_, LOCK_UN);
  ::close(descriptor_);
}

std::string isoTimestampNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

RunLog::RunLog(MPI_Comm comm, const fs::path& path, bool echo) : echo_(echo) {
  MPI_Comm_rank(comm, &rank_);
  if (rank_ == 0) {
    out_.open(path, std::ios::app);
    if (!out_) throw std::runtime_error("cannot open log file " + path.string());
  }
}

void RunLog::write(const std::string& tag, const std::string& line) {
  if (rank_ != 0) return;
  out_ << isoTimestampNow() << ' ' << tag << ' ' << line << '\n' << std::flush;
}

void RunLog::info(const std::string& line) {
  write("info", line);
  if (rank_ == 0 && echo_) std::cout << line << std::endl;
}

void RunLog::warn(const std::string& line) {
  write("warning", line);
  if (rank_ == 0) std::cerr << "warning: " << line << std::endl;
}

void RunLog::error(const std::string& line) {
  write("error", line);
}

void RunLog::record(const std::string& line) {
  write("info", line);
}

MonitorTable::MonitorTable(MPI_Comm comm, fs::path path, std::vector<std::string> columns)
    : comm_(comm), path_(std::move(path)), columns_(std::move(columns)) {
  MPI_Comm_rank(comm, &rank_);
}

void MonitorTable::open(std::ios::openmode mode) {
  out_.open(path_, mode);
  if (!out_) throw std::runtime_error("cannot open " + path_.string() + " for writing");
}

std::string MonitorTable::headerLine() const {
  std::string header = "time,dt,step";
  for (const auto& c : columns_) {
    header += ',';
    header += c;
  }
  return header + '\n';
}

void MonitorTable::start() {
  collectively(comm_, [&] {
    if (rank_ != 0) return;
    writeFileAtomically(path_, headerLine());
    open(std::ios::app);
  });
}

void MonitorTable::resume(double time) {
  collectively(comm_, [&] { resumeOnRankZero(time); });
}

void MonitorTable::resumeOnRankZero(double time) {
  if (rank_ != 0) return;
  std::string kept = headerLine();
  if (fs::exists(path_)) {
    const std::string text = readFile(path_);
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);  // the old header: the columns are this case's now
    const auto commas = static_cast<long>(columns_.size()) + 2;
    std::size_t consumed = line.size() + 1;
    while (std::getline(lines, line)) {
      consumed += line.size() + 1;
      // A row cut short by a crash has fewer fields or no newline: it is dropped.
      if (consumed > text.size() || std::count(line.begin(), line.end(), ',') != commas) continue;
      char* end = nullptr;
      const double t = std::strtod(line.c_str(), &end);
      if (end != line.c_str() && t <= time) kept += line + '\n';
    }
  }
  writeFileAtomically(path_, kept);
  open(std::ios::app);
}

void MonitorTable::add(double time, double dt, long long step, const std::vector<double>& values) {
  collectively(comm_, [&] { appendOnRankZero(time, dt, step, values); });
}

void MonitorTable::appendOnRankZero(double time, double dt, long long step,
                                    const std::vector<double>& values) {
  if (rank_ != 0) return;
  std::string row = formatNumber(time);
  row += ',';
  row += formatNumber(dt);
  row += ',';
  row += std::to_string(step);
  for (double v : values) {
    row += ',';  // appended piecewise: GCC 12 warns falsely on "," + std::string
    row += formatNumber(v);
  }
  row += '\n';
  out_ << row << std::flush;
  if (!out_) {
    const std::string cause = describeWriteFailure(path_, errno);
    throw std::runtime_error("cannot append to " + path_.string() + ": " +
                             (cause.empty() ? "write error" : cause));
  }
}

Manifest::Manifest(MPI_Comm comm, fs::path path) : comm_(comm), path_(std::move(path)) {
  MPI_Comm_rank(comm, &rank_);
}

void Manifest::setRaw(const std::string& key, std::string text) {
  for (auto& [k, v] : entries_)
    if (k == key) {
      v = std::move(text);
      return;
    }
  entries_.emplace_back(key, std::move(text));
}

void Manifest::set(const std::string& key, const std::string& value) {
  setRaw(key, quoted(value));
}
void Manifest::set(const std::string& key, double value) {
  setRaw(key, formatNumber(value));
}
void Manifest::set(const std::string& key, long long value) {
  setRaw(key, std::to_string(value));
}
void Manifest::set(const std::string& key, const std::vector<std::string>& values) {
  std::string list = "[";
  for (const std::string& value : values) list += (list.size() > 1 ? ", " : "") + quoted(value);
  setRaw(key, list + "]");
}

void Manifest::write() const {
  collectively(comm_, [&] { writeOnRankZero(); });
}

void Manifest::writeOnRankZero() const {
  if (rank_ != 0) return;
  std::string text = "# granflow run manifest\n";
  for (const auto& [k, v] : entries_) text += k + ": " + v + "\n";
  writeFileAtomically(path_, text);
}

}  // namespace granflow
