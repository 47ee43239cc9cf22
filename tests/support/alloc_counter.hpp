#pragma once
// The unit tests' name for the allocation counter of qplan_plugin_checks
// (qplan/check/allocation_counter.hpp). Link qplan_alloc_counter into the test
// binary: it replaces the global operator new family and interposes
// malloc/calloc/realloc (Eigen allocates through malloc, not new).
#include "qplan/check/allocation_counter.hpp"

namespace qplan::test {

using check::AllocationScope;
using check::countedAllocations;
using check::kCanCountAllocations;
using check::setCountingAllocations;

}  // namespace qplan::test
