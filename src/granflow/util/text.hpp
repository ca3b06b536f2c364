#pragma once
// Small text helpers for messages.

#include <string>
#include <vector>

namespace granflow {

// "a, b, c" (or with another separator).
inline std::string joinedNames(const std::vector<std::string>& names,
                               const std::string& separator = ", ") {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : separator) + name;
  return text;
}

}  // namespace granflow
