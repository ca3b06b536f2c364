#include "granflow/io/profile_writer.hpp"

#include <cstdio>
#include <stdexcept>

#include "granflow/io/atomic_file.hpp"

namespace granflow {

std::filesystem::path profilePath(const std::filesystem::path& folder, const std::string& stem,
                                  double time) {
  char suffix[64];
  std::snprintf(suffix, sizeof suffix, "_t%.6f.csv", time);
  return folder / "profiles" / (stem + suffix);
}

void writeProfileCsv(const std::filesystem::path& file, const std::string& comment,
                     const std::vector<ProfileColumn>& columns) {
  std::string text = "# " + comment + "\n";
  for (std::size_t c = 0; c < columns.size(); ++c) text += (c == 0 ? "" : ",") + columns[c].name;
  text += "\n";
  const std::size_t rows = columns.empty() ? 0 : columns.front().values.size();
  for (const ProfileColumn& column : columns)
    if (column.values.size() != rows)
      throw std::invalid_argument("profile " + file.string() + ": column " + column.name + " has " +
                                  std::to_string(column.values.size()) + " values, the first " +
                                  std::to_string(rows));
  char number[32];
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns.size(); ++c) {
      std::snprintf(number, sizeof number, "%.10g", columns[c].values[r]);
      text += number;
      text += c + 1 == columns.size() ? "\n" : ",";
    }
  writeFileAtomically(file, text);
}

}  // namespace granflow
