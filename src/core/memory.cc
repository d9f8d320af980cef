#include "core/memory.h"

#include <malloc.h>
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

namespace headclone {

namespace {
constexpr size_t kReserveBytes = size_t{1} << 30;
constexpr int kTrimBytes = 1536 << 20;  // free memory at the heap's top beyond this is returned
static_assert(kTrimBytes > static_cast<long long>(kReserveBytes),
              "the reserve must not be returned as soon as it is freed");
constexpr uintptr_t kHugePage = uintptr_t{2} << 20;
}  // namespace

void UseOneRetainingHeap() {
  mallopt(M_MMAP_MAX, 0);                 // no separate mappings for large blocks
  mallopt(M_TRIM_THRESHOLD, kTrimBytes);  // freed memory stays in the heap
  mallopt(M_ARENA_MAX, 1);                // one arena for every thread (few, large allocations)
  // The reserve: the heap grown by one block that is never touched here, its whole huge pages
  // marked, and the block freed into the heap's top, which later blocks are cut from.
  void* block = std::malloc(kReserveBytes);
  if (!block) return;  // (strict overcommit) the heap simply grows as it needs
  const uintptr_t at = reinterpret_cast<uintptr_t>(block);
  const uintptr_t begin = (at + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = (at + kReserveBytes) & ~(kHugePage - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  std::free(block);
}

}  // namespace headclone
