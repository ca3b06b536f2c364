#include "granflow/io/run_folder.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "granflow/io/atomic_file.hpp"

namespace granflow {
namespace fs = std::filesystem;

namespace {

// Rank 0 decides; everyone gets the same verdict (an empty string means success).
std::string prepareOnRankZero(const fs::path& folder, bool force, bool resume) {
  std::error_code ec;
  if (fs::exists(folder, ec)) {
    if (!fs::is_directory(folder)) return folder.string() + " exists and is not a folder";
    if (resume) return "";
    if (!force)
      return "run folder " + folder.string() +
             " already exists; use --force to overwrite it or --output to choose another";
    const bool empty = fs::is_empty(folder, ec);
    if (!empty && !fs::exists(folder / "manifest.yaml"))
      return "refusing to empty " + folder.string() +
             " with --force: it is not a granflow run folder (no manifest.yaml)";
    for (const auto& entry : fs::directory_iterator(folder)) fs::remove_all(entry.path(), ec);
    if (ec) return "cannot empty " + folder.string() + ": " + ec.message();
    return "";
  }
  fs::create_directories(folder, ec);
  if (ec) return "cannot create run folder " + folder.string() + ": " + ec.message();
  return "";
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

void prepareRunFolder(MPI_Comm comm, const fs::path& folder, bool force, bool resume) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string verdict;
  if (rank == 0) verdict = prepareOnRankZero(folder, force, resume);
  int length = static_cast<int>(verdict.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, comm);
  verdict.resize(static_cast<std::size_t>(length));
  MPI_Bcast(verdict.data(), length, MPI_CHAR, 0, comm);
  if (!verdict.empty()) throw std::runtime_error(verdict);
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

MonitorTable::MonitorTable(MPI_Comm comm, fs::path path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
  MPI_Comm_rank(comm, &rank_);
}

void MonitorTable::add(double time, double dt, long long step, const std::vector<double>& values) {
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
  rows_.push_back(std::move(row));
}

void MonitorTable::flush() const {
  if (rank_ != 0) return;
  std::string text = "time,dt,step";
  for (const auto& c : columns_) {
    text += ',';
    text += c;
  }
  text += '\n';
  for (const auto& row : rows_) text += row + '\n';
  writeFileAtomically(path_, text);
}

void MonitorTable::resume(double time) {
  rows_.clear();
  if (rank_ != 0 || !fs::exists(path_)) return;
  std::istringstream text(readFile(path_));
  std::string line;
  std::getline(text, line);  // header
  while (std::getline(text, line)) {
    if (line.empty()) continue;
    if (std::stod(line.substr(0, line.find(','))) <= time) rows_.push_back(line);
  }
}

Manifest::Manifest(MPI_Comm comm, fs::path path) : path_(std::move(path)) {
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

void Manifest::write() const {
  if (rank_ != 0) return;
  std::string text = "# granflow run manifest\n";
  for (const auto& [k, v] : entries_) text += k + ": " + v + "\n";
  writeFileAtomically(path_, text);
}

}  // namespace granflow
