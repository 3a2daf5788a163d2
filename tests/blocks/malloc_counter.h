// Counts calls to malloc, calloc and realloc in the test binary that includes this header, so a
// test can check that evaluation functions never touch the heap. Unlike counting operator new,
// this also sees Eigen's temporaries, which Eigen allocates with malloc. Works with glibc, whose
// real allocator stays reachable as __libc_malloc. Include it from exactly one .cc file per test
// binary. Under AddressSanitizer (which owns malloc itself) counting is off: malloc_counting_works
// is false and tests should skip.
#pragma once

#include <cstddef>

#include "tests/support/sanitizers.h"

namespace rigflow::testing {

inline long malloc_count = 0;
inline bool malloc_counting = false;

template <class Function>
long mallocs_during(Function&& function) {
  malloc_count = 0;
  malloc_counting = true;
  function();
  malloc_counting = false;
  return malloc_count;
}

}  // namespace rigflow::testing

#define RIGFLOW_MALLOC_COUNTING (!RIGFLOW_UNDER_ASAN)

namespace rigflow::testing {
constexpr bool malloc_counting_works = RIGFLOW_MALLOC_COUNTING != 0;
}

#if RIGFLOW_MALLOC_COUNTING
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* memory, std::size_t size);

// These definitions in the executable take the place of glibc's for the whole process.
void* malloc(std::size_t size) {
  if (rigflow::testing::malloc_counting) ++rigflow::testing::malloc_count;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (rigflow::testing::malloc_counting) ++rigflow::testing::malloc_count;
  return __libc_calloc(count, size);
}
void* realloc(void* memory, std::size_t size) {
  if (rigflow::testing::malloc_counting) ++rigflow::testing::malloc_count;
  return __libc_realloc(memory, size);
}
}
#endif
