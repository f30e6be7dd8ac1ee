#pragma once
// Whether this translation unit is compiled with AddressSanitizer or ThreadSanitizer, for the
// few places that act differently under one (suppressions compiled into a program, the
// allocation counter of the tests, a test the runtime cannot run). GCC says so with
// __SANITIZE_ADDRESS__ and __SANITIZE_THREAD__, clang with __has_feature. Each macro is 0 or 1.
#if defined(__SANITIZE_ADDRESS__)
#define CRISP_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CRISP_ADDRESS_SANITIZER 1
#endif
#endif
#ifndef CRISP_ADDRESS_SANITIZER
#define CRISP_ADDRESS_SANITIZER 0
#endif

#if defined(__SANITIZE_THREAD__)
#define CRISP_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CRISP_THREAD_SANITIZER 1
#endif
#endif
#ifndef CRISP_THREAD_SANITIZER
#define CRISP_THREAD_SANITIZER 0
#endif
