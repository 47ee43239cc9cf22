// Replacement allocation functions for checks that assert "no heap allocation".
// Only <cstddef>, <new> and <atomic> are included, so that the C library's
// own malloc declarations do not clash with the interposed definitions.
#include "qplan/check/allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <new>

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void __libc_free(void* ptr);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::size_t> g_count{0};

inline void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
}

void* allocate(std::size_t size) {
  note();
  void* p = __libc_malloc(size == 0 ? 1 : size);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

namespace qplan::check {
std::size_t countedAllocations() {
  return g_count.load();
}
void setCountingAllocations(bool on) {
  g_counting.store(on);
}
}  // namespace qplan::check

extern "C" {
void* malloc(std::size_t size) noexcept {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  note();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  note();
  return __libc_realloc(ptr, size);
}
void free(void* ptr) noexcept {
  __libc_free(ptr);
}
}

void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  note();
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  note();
  return __libc_malloc(size == 0 ? 1 : size);
}
void operator delete(void* ptr) noexcept {
  __libc_free(ptr);
}
void operator delete[](void* ptr) noexcept {
  __libc_free(ptr);
}
void operator delete(void* ptr, std::size_t) noexcept {
  __libc_free(ptr);
}
void operator delete[](void* ptr, std::size_t) noexcept {
  __libc_free(ptr);
}

#else

namespace qplan::check {
std::size_t countedAllocations() {
  return 0;
}
void setCountingAllocations(bool) {}
}  // namespace qplan::check

#endif
