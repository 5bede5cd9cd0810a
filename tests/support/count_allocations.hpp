// Counts every heap allocation of the test executable that includes it: malloc, calloc and
// realloc are replaced (Eigen allocates with malloc, operator new ends in malloc too) and
// forward to glibc's __libc_* entry points. Include it in one source file per executable;
// not usable under AddressSanitizer, whose allocator owns malloc (CMakeLists skips the
// *_no_alloc tests there).
#pragma once

#include <atomic>
#include <cstddef>

namespace rea::test {
inline std::atomic<long> g_allocations{0};
}  // namespace rea::test

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* malloc(size_t n) {
  ++rea::test::g_allocations;
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  ++rea::test::g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  ++rea::test::g_allocations;
  return __libc_realloc(p, n);
}
}
