// SPDX-License-Identifier: Apache-2.0
#pragma once
// Counts heap allocations (malloc, calloc, realloc, aligned_alloc, operator new) made by this process,
// in the spirit of Drake's LimitMalloc. Link duet::alloc_counter into a test to enable it.
#include <cstddef>

namespace duet::testing {

/// Number of heap allocations since the process started, by any thread.
std::size_t allocation_count();
/// Number of heap allocations made by the calling thread.
std::size_t thread_allocation_count();

/// Prints a backtrace to stderr for every allocation of the calling thread while on (diagnostics).
void trace_allocations(bool on);

/// Counts the allocations the calling thread makes during the scope's lifetime (other threads — e.g. a DDS
/// vendor's receive threads — are not charged to it).
class AllocationScope {
 public:
  AllocationScope() : start_(thread_allocation_count()) {}
  std::size_t allocations() const { return thread_allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace duet::testing
