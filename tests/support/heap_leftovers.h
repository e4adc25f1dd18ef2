#pragma once
// For tests that a computation does not depend on what the heap held before it.
#include <cstddef>
#include <cstdlib>
#include <vector>

namespace halfcar::testing {

// Allocates blocks of 1 to 16 doubles, fills them with `value` and frees them, so that the
// next small allocations reuse them holding `value` (beyond the allocator's own first 16
// bytes of each, which hold its pointers).
inline void LeaveHeapHolding(double value) {
  std::vector<double*> blocks;
  for (int round = 0; round < 8; ++round) {
    for (std::size_t doubles = 1; doubles <= 16; ++doubles) {
      auto* b = static_cast<double*>(std::malloc(doubles * sizeof(double)));
      for (std::size_t i = 0; i < doubles; ++i) b[i] = value;
      blocks.push_back(b);
    }
  }
  for (double* b : blocks) std::free(b);
}

}  // namespace halfcar::testing
