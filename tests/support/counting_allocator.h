#pragma once

// A counting global allocator for the tests that check "no heap allocation while stepping". Linking
// tests/support into a test executable replaces the global operator new/delete and
// malloc/calloc/realloc/free (SUNDIALS is C and allocates with malloc) by versions that count
// while an AllocationCounter is alive.

#include <atomic>

namespace forcesync::test {

extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;

/// Counts the heap allocations made while it is alive (only one may be alive at a time).
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations.store(0);
    g_counting.store(true);
  }
  ~AllocationCounter() { g_counting.store(false); }
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long count() const { return g_allocations.load(); }
};

}  // namespace forcesync::test
