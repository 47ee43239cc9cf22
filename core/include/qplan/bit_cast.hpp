#pragma once
// A double as its IEEE-754 bit pattern and back (what C++20's std::bit_cast
// does; this code is C++17): exact, no conversion. The weights and state
// files, the trainer's checkpoint index and the replay rings store doubles so.
#include <cstdint>
#include <cstring>

namespace qplan {

inline std::uint64_t bitsOf(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

inline double doubleFromBits(std::uint64_t bits) {
  double value = 0.0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

}  // namespace qplan
