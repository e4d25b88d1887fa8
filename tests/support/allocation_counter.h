// Counts heap allocations made by the calling thread, for tests that prove a step allocates
// nothing. Link tests/support/allocation_counter.cpp (it replaces global operator new/delete and
// malloc's C++ entry points for the whole test binary).
//
// Example:
//   plexus::testing::AllocationScope scope;
//   component.Step(...);
//   EXPECT_EQ(scope.allocations(), 0u);
#pragma once

#include <cstdint>

namespace plexus::testing {

// Allocations by this thread since the process started.
std::uint64_t ThreadAllocationCount();

class AllocationScope {
 public:
  AllocationScope() : start_(ThreadAllocationCount()) {}
  std::uint64_t allocations() const { return ThreadAllocationCount() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace plexus::testing
