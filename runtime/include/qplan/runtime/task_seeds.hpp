#pragma once
// Task seeds for reset(). Training, evaluation-curve and test tasks come from
// disjoint ranges by construction: the stream sits in the top byte.
#include <cstdint>

namespace qplan::runtime {

enum class TaskStream : std::uint8_t { Training = 1, EvaluationCurve = 2, Test = 3 };

inline std::uint64_t taskSeed(TaskStream stream, std::uint32_t run_seed, std::uint32_t index) {
  return (static_cast<std::uint64_t>(stream) << 56) |
         (static_cast<std::uint64_t>(run_seed & 0xFFFFFFu) << 32) | index;
}

}  // namespace qplan::runtime
