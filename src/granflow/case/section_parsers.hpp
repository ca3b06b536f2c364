#pragma once
// Helpers shared by the parsers of the case sections (case_parser.cpp and its neighbours).

#include <algorithm>
#include <array>
#include <string_view>
#include <vector>

#include "granflow/case/case_yaml.hpp"

namespace granflow::case_detail {

template <typename T>
void copyInto(std::array<T, 3>& target, const std::vector<T>& values) {
  std::copy(values.begin(), values.end(), target.begin());
}

inline double optionalNumber(const Map& map, std::string_view key, double fallback,
                             const Range& range) {
  const auto value = map.find(key);
  return value ? toNumber(*value, range) : fallback;
}

}  // namespace granflow::case_detail
