// The count of operator new calls that tests/blocks/allocation_counter.h's replacement makes,
// for a test file of a binary in which another file includes that header (it defines the
// replacement, which a binary must have exactly once).
#pragma once

#include <atomic>

namespace rigflow::testing {

inline std::atomic<long> allocation_count{0};

// The number of operator new calls made while running `function`.
template <class Function>
long allocations_during(Function&& function) {
  const long before = allocation_count.load();
  function();
  return allocation_count.load() - before;
}

}  // namespace rigflow::testing
