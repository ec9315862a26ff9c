// Replacement global operator new/delete for the node binaries: forward to the
// C allocator and count per thread (a thread_local increment, no atomics, no
// locks). Every form that allocates is replaced so each allocation is seen once;
// the deletes must match (aligned forms use aligned_alloc, plain ones malloc;
// both are released by free).
#include <cstdlib>
#include <new>

#include "fcs/runtime/alloc_count.hpp"

namespace {

thread_local std::uint64_t t_allocations = 0, t_dds_allocations = 0;
thread_local int t_dds_depth = 0;

}  // namespace

// Under ASan/TSan the sanitizer runtime owns operator new (clang links its own
// definitions statically: a second set does not link) and checks new/delete
// pairing: no replacement then, and the counts stay 0.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define FCS_SANITIZER_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FCS_SANITIZER_ALLOCATOR 1
#endif

#ifndef FCS_SANITIZER_ALLOCATOR
namespace {

void count() noexcept {
  ++t_allocations;
  if (t_dds_depth > 0) ++t_dds_allocations;
}

void* allocate(std::size_t size) {
  count();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* allocateAligned(std::size_t size, std::align_val_t align) {
  count();
  const auto a = static_cast<std::size_t>(align);
  const std::size_t rounded = (size + a - 1) / a * a;  // aligned_alloc wants a multiple of the alignment
  if (void* p = std::aligned_alloc(a, rounded == 0 ? a : rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void* operator new(std::size_t size, std::align_val_t align) { return allocateAligned(size, align); }
void* operator new[](std::size_t size, std::align_val_t align) { return allocateAligned(size, align); }
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  try {
    return allocateAligned(size, align);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t& tag) noexcept {
  return operator new(size, align, tag);
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
#endif  // FCS_SANITIZER_ALLOCATOR

namespace fcs::runtime {
std::uint64_t threadAllocations() noexcept { return t_allocations; }
std::uint64_t threadDdsAllocations() noexcept { return t_dds_allocations; }
DdsSection::DdsSection() noexcept { ++t_dds_depth; }
DdsSection::~DdsSection() { --t_dds_depth; }
}  // namespace fcs::runtime
