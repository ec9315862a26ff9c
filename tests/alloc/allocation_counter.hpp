#pragma once
// Counters behind the replaced global operator new/delete of fcs_alloc_tests
// (alloc_hooks.cpp), and an RAII scope that reads their change.
#include <cstdint>

namespace fcs::alloc_test {

struct AllocationCounts {
  std::uint64_t news = 0;     ///< calls of any operator new / new[] (plain, aligned, nothrow)
  std::uint64_t deletes = 0;  ///< calls of any operator delete / delete[] with a non-null pointer
  std::uint64_t mallocs = 0;  ///< direct malloc/calloc/realloc/aligned_alloc/posix_memalign calls (see below)
  std::uint64_t frees = 0;    ///< direct free calls with a non-null pointer
};

/// Totals since program start. The malloc-family counts cover code linked
/// statically into the test executable (the tests, gtest, fcs_core with its
/// inlined Eigen) and stay zero when mallocHooked() is false.
AllocationCounts allocationCounts() noexcept;

/// Whether the malloc family is wrapped at link time (fcs_core static).
bool mallocHooked() noexcept;

/// Counts what happens between its construction and each query.
class AllocationCounter {
 public:
  AllocationCounter() noexcept : start_(allocationCounts()) {}

  std::uint64_t allocations() const noexcept { return allocationCounts().news - start_.news; }
  std::uint64_t deallocations() const noexcept { return allocationCounts().deletes - start_.deletes; }
  std::uint64_t mallocs() const noexcept { return allocationCounts().mallocs - start_.mallocs; }
  std::uint64_t frees() const noexcept { return allocationCounts().frees - start_.frees; }
  /// Every heap event of either kind.
  std::uint64_t total() const noexcept { return allocations() + deallocations() + mallocs() + frees(); }

 private:
  AllocationCounts start_;
};

}  // namespace fcs::alloc_test
