#pragma once
// A reproducible number in [-1, 1] from global indices (a splitmix64 finaliser of the mixed
// indices): the same field on any decomposition over ranks, for test data.

#include <cstdint>

namespace granflow::test_support {

inline double hashed(int i, int j, int k, int salt) {
  std::uint64_t x = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(k) * 0xD6E8FEB86659FD93ull ^
                    static_cast<std::uint64_t>(salt) * 0x165667B19E3779F9ull;
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) / static_cast<double>(1ull << 52) * 2.0 - 1.0;
}

}  // namespace granflow::test_support
