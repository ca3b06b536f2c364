#include "granflow/case/case_config.hpp"

namespace granflow {

int CaseConfig::lineOf(const std::string& key_path) const {
  std::string path = key_path;
  while (!path.empty()) {
    if (const auto found = key_lines.find(path); found != key_lines.end()) return found->second;
    // The parent of "a.b[2].c" is "a.b[2]", then "a.b", then "a".
    const auto cut = path.find_last_of(".[");
    if (cut == std::string::npos) break;
    path.erase(cut);
  }
  return source_path.empty() ? 0 : 1;
}

}  // namespace granflow
