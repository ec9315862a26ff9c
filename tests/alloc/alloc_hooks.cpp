// Counting replacements of every global operator new / delete, forwarding to
// the C allocator. With FCS_ALLOC_WRAP_MALLOC the malloc family is also
// wrapped (linker --wrap), and operator new calls the real functions so each
// allocation is counted once, in one counter.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"

#ifndef FCS_ALLOC_WRAP_MALLOC
#define FCS_ALLOC_WRAP_MALLOC 0
#endif

namespace {

std::atomic<std::uint64_t> g_news{0};
std::atomic<std::uint64_t> g_deletes{0};
std::atomic<std::uint64_t> g_mallocs{0};
std::atomic<std::uint64_t> g_frees{0};

void bump(std::atomic<std::uint64_t>& counter) noexcept { counter.fetch_add(1, std::memory_order_relaxed); }

}  // namespace

#if FCS_ALLOC_WRAP_MALLOC
extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void __real_free(void* p);
void* __real_aligned_alloc(std::size_t alignment, std::size_t size);
int __real_posix_memalign(void** out, std::size_t alignment, std::size_t size);

void* __wrap_malloc(std::size_t size) {
  bump(g_mallocs);
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  bump(g_mallocs);
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  bump(g_mallocs);
  return __real_realloc(p, size);
}
void __wrap_free(void* p) {
  if (p != nullptr) bump(g_frees);
  __real_free(p);
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) {
  bump(g_mallocs);
  return __real_aligned_alloc(alignment, size);
}
int __wrap_posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  bump(g_mallocs);
  return __real_posix_memalign(out, alignment, size);
}
}  // extern "C"
#endif

namespace {

void* rawMalloc(std::size_t size) noexcept {
#if FCS_ALLOC_WRAP_MALLOC
  return __real_malloc(size);
#else
  return std::malloc(size);
#endif
}

void* rawAlignedAlloc(std::size_t alignment, std::size_t size) noexcept {
  size = (size + alignment - 1) / alignment * alignment;  // C11: a multiple of the alignment
#if FCS_ALLOC_WRAP_MALLOC
  return __real_aligned_alloc(alignment, size);
#else
  return std::aligned_alloc(alignment, size);
#endif
}

void rawFree(void* p) noexcept {
#if FCS_ALLOC_WRAP_MALLOC
  __real_free(p);
#else
  std::free(p);
#endif
}

/// operator new semantics: retry through the new-handler, else std::bad_alloc.
void* allocate(std::size_t size, std::size_t alignment) {
  bump(g_news);
  if (size == 0) size = 1;
  for (;;) {
    void* p = alignment == 0 ? rawMalloc(size) : rawAlignedAlloc(alignment, size);
    if (p != nullptr) return p;
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void* allocateNothrow(std::size_t size, std::size_t alignment) noexcept {
  try {
    return allocate(size, alignment);
  } catch (...) {
    return nullptr;
  }
}

void deallocate(void* p) noexcept {
  if (p == nullptr) return;
  bump(g_deletes);
  rawFree(p);
}

std::size_t alignOf(std::align_val_t a) noexcept { return static_cast<std::size_t>(a); }

}  // namespace

namespace fcs::alloc_test {

AllocationCounts allocationCounts() noexcept {
  AllocationCounts c;
  c.news = g_news.load(std::memory_order_relaxed);
  c.deletes = g_deletes.load(std::memory_order_relaxed);
  c.mallocs = g_mallocs.load(std::memory_order_relaxed);
  c.frees = g_frees.load(std::memory_order_relaxed);
  return c;
}

bool mallocHooked() noexcept { return FCS_ALLOC_WRAP_MALLOC != 0; }

}  // namespace fcs::alloc_test

// --- the replaceable global allocation functions ([new.delete]) -------------

void* operator new(std::size_t size) { return allocate(size, 0); }
void* operator new[](std::size_t size) { return allocate(size, 0); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocateNothrow(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocateNothrow(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return allocate(size, alignOf(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocate(size, alignOf(a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocateNothrow(size, alignOf(a));
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocateNothrow(size, alignOf(a));
}

void operator delete(void* p) noexcept { deallocate(p); }
void operator delete[](void* p) noexcept { deallocate(p); }
void operator delete(void* p, std::size_t) noexcept { deallocate(p); }
void operator delete[](void* p, std::size_t) noexcept { deallocate(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { deallocate(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { deallocate(p); }
void operator delete(void* p, std::align_val_t) noexcept { deallocate(p); }
void operator delete[](void* p, std::align_val_t) noexcept { deallocate(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { deallocate(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { deallocate(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { deallocate(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { deallocate(p); }
