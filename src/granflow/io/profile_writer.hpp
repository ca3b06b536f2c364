#pragma once
// Profiles that solvers declare, written as CSV files under a run's profiles/ folder: a comment
// line, a header of column names and one row per point, every value as %.10g. The solver hands
// over the numbers (on the rank that writes); io/ formats and writes the file atomically.

#include <filesystem>
#include <string>
#include <vector>

namespace granflow {

struct ProfileColumn {
  std::string name;
  std::vector<double> values;  // one per row; all columns of a profile have the same length
};

// `folder`/profiles/`stem`_t<time, %.6f>.csv, e.g. profiles/column_t17000.000000.csv.
std::filesystem::path profilePath(const std::filesystem::path& folder, const std::string& stem,
                                  double time);

// Writes "# <comment>\n", the column names joined by commas, then the rows (atomically).
void writeProfileCsv(const std::filesystem::path& file, const std::string& comment,
                     const std::vector<ProfileColumn>& columns);

}  // namespace granflow
