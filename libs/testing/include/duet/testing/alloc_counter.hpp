// SPDX-License-Identifier: Apache-2.0
#pragma once
// Counts heap allocations (malloc, calloc, realloc, aligned_alloc, operator new) made by this process,
// in the spirit of Drake's LimitMalloc. Link duet::alloc_counter into a test to enable it.
#include <cstddef>

namespace duet::testing {

/// Number of heap allocations since the process started.
std::size_t allocation_count();

/// Counts the allocations made during its lifetime.
class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()) {}
  std::size_t allocations() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace duet::testing
