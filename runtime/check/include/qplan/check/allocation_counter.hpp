#pragma once
// Counts heap allocations made while counting is on. Linking the library
// qplan_alloc_counter into an executable replaces the global operator new
// family and interposes malloc/calloc/realloc for the whole process, plugins
// included (Eigen allocates through malloc, not new). The cost while counting
// is off is one relaxed atomic load per allocation.
#include <cstddef>

namespace qplan::check {

/// Sanitizers own malloc, so the counter cannot interpose it there.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kCanCountAllocations = false;
#else
inline constexpr bool kCanCountAllocations = true;
#endif

/// Allocations counted so far (only while counting is on).
std::size_t countedAllocations();
void setCountingAllocations(bool on);

/// Counts the allocations made during its lifetime.
class AllocationScope {
 public:
  AllocationScope() : start_(countedAllocations()) { setCountingAllocations(true); }
  ~AllocationScope() { setCountingAllocations(false); }
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  std::size_t count() const { return countedAllocations() - start_; }

 private:
  std::size_t start_;
};

}  // namespace qplan::check
