// Counts calls to the global operator new in the test binary that includes this header, so a
// test can check that a block's evaluation functions do not allocate. Include it from exactly
// one .cc file per test binary (it replaces the global operator new and delete).
// Eigen's dynamic matrices allocate with malloc, not operator new, and are not counted.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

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

// GCC cannot see that every allocation here comes from malloc and warns about free().
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++rigflow::testing::allocation_count;
  if (void* memory = std::malloc(size == 0 ? 1 : size)) return memory;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }
#pragma GCC diagnostic pop
