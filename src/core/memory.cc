#include "core/memory.h"

#include <malloc.h>

namespace headclone {

void UseOneRetainingHeap() {
  mallopt(M_MMAP_MAX, 0);              // no separate mappings for large blocks
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // freed memory stays in the heap
  mallopt(M_ARENA_MAX, 1);             // one arena for every thread (few, large allocations)
}

}  // namespace headclone
