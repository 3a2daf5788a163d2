// Counts calls to the global operator new in the test binary that includes this header, so a
// test can check that a block's evaluation functions do not allocate. Include it from exactly
// one .cc file per test binary (it replaces the global operator new and delete); other files of
// that binary include allocation_count.h.
// Eigen's dynamic matrices allocate with malloc, not operator new, and are not counted.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

#include "tests/blocks/allocation_count.h"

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
