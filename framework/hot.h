// RIGFLOW_HOT marks a function the solver calls thousands of times a second (the right-hand
// side, the root function and the schedule loops they run). GCC and Clang then place it in
// .text.hot beside the others, so the hot path's instruction-cache footprint no longer depends
// on where the linker puts the rest of the library.
#pragma once

#if defined(__GNUC__)
#define RIGFLOW_HOT __attribute__((hot))
#else
#define RIGFLOW_HOT
#endif
