#pragma once
// Counts the heap allocations of a test program: every operator new and every malloc (Eigen
// allocates with malloc, NLopt's C code too), so that a test can show that a real-time call
// allocates nothing: compare allocations() before and after. glibc's __libc_malloc lets the test
// interpose malloc. Include this header in exactly one source of a test program (it defines the
// replacements).
#include <atomic>
#include <cstddef>
#include <new>

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void __libc_free(void* p);

namespace fracpp_test {
inline std::atomic<long long> g_allocations{0};
inline std::atomic<long long> g_new_calls{0};
/// Heap allocations made by the program so far (operator new and malloc).
inline long long allocations() { return g_allocations.load(std::memory_order_relaxed); }
/// The operator new calls among them (C++ allocations; a C library's malloc is not one).
inline long long new_calls() { return g_new_calls.load(std::memory_order_relaxed); }
}  // namespace fracpp_test

extern "C" void* malloc(std::size_t size) noexcept {
  fracpp_test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
// noinline: GCC would otherwise pair an inlined allocation with new/delete expressions and warn.
__attribute__((noinline)) void* operator new(std::size_t size) {
  fracpp_test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  fracpp_test::g_new_calls.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  fracpp_test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  fracpp_test::g_new_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size == 0 ? 1 : size);
}
__attribute__((noinline)) void operator delete(void* p) noexcept { __libc_free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
