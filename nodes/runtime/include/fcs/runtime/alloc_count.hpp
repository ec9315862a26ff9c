#pragma once
// Heap allocations made by the calling thread, counted by the node runtime's
// replacement of the global operator new (src/alloc_count.cpp). The executor
// uses it to report allocations inside each node's loop after warm-up (target:
// none). It counts C++ allocations (operator new, which the standard library
// and Fast DDS use); a direct malloc() is not seen. Sanitizer builds
// (-DFCS_SANITIZE) keep the sanitizer's operator new: the counts stay 0.
#include <cstdint>

namespace fcs::runtime {

std::uint64_t threadAllocations() noexcept;
/// Of those, the ones made inside a DdsSection (Fast DDS calls).
std::uint64_t threadDdsAllocations() noexcept;

/// Marks the calling thread as inside a Fast DDS call for its lifetime, so its
/// allocations are told apart from the node's own (Writer::write uses it).
class DdsSection {
 public:
  DdsSection() noexcept;
  ~DdsSection();
  DdsSection(const DdsSection&) = delete;
  DdsSection& operator=(const DdsSection&) = delete;
};

}  // namespace fcs::runtime
