#pragma once
// For an executable that links qplan_alloc_counter beside qplan_plugin_checks
// (the allocation checker, test binaries): lets the "no allocation" checks
// count with the counter it links.
#include "qplan/check/allocation_counter.hpp"
#include "qplan/check/plugin_checks.hpp"

namespace qplan::check {

/// Installs the linked counter; false (nothing installed) under a sanitizer,
/// which owns malloc. Call it before any check runs.
inline bool installLinkedAllocationCounter() {
  if (kCanCountAllocations)
    installAllocationCounter({&countedAllocations, &setCountingAllocations});
  return kCanCountAllocations;
}

}  // namespace qplan::check
