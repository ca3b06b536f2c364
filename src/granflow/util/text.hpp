#pragma once
// Small text helpers for messages.

#include <cstdint>
#include <cstdio>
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

// A number as %.6g: times and sizes in messages and file headers ("17000", "0.0001").
inline std::string formatShort(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// A 64-bit value as 16 hex digits (checksums, digests, run ids).
inline std::string hexDigits(std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

}  // namespace granflow
