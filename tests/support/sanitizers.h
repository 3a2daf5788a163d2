// RIGFLOW_UNDER_ASAN is 1 when the test is compiled with AddressSanitizer, by g++ (which defines
// __SANITIZE_ADDRESS__) or by clang (which, in version 14, only answers __has_feature).
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define RIGFLOW_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RIGFLOW_UNDER_ASAN 1
#endif
#endif
#ifndef RIGFLOW_UNDER_ASAN
#define RIGFLOW_UNDER_ASAN 0
#endif
