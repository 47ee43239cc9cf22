#pragma once
// Counts heap allocations made while a scope is active. Link alloc_counter.cpp
// into the test binary: it replaces the global operator new family and
// interposes malloc/calloc/realloc (Eigen allocates through malloc, not new).
#include <cstddef>

namespace qplan::test {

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

}  // namespace qplan::test
