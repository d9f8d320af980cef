#pragma once
// The process's heap policy, set once at the start of main (the CLI and the benchmarks).

namespace headclone {

/// Texture images and framebuffers are tens of megabytes, and a page fault costs more than the
/// image arithmetic on a page (about 16 us a page on the virtual machines this runs on). glibc
/// would map and unmap each large block and give every thread its own arena; instead every block
/// is served from one heap that keeps freed memory for the next one, whichever thread frees it.
/// Measured (docs/range_scans.md): with one arena a batch of 8 LPS scans at -j 2 takes 8.9–10.1 s
/// instead of 11.6 s, and a worker thread's texture stage no longer runs 45 % slower than the
/// main thread's (its own arena faulted 2.3 times as many pages).
///
/// The heap's first gigabyte is set aside at once, untouched, and marked for transparent huge
/// pages: where the kernel grants them on request (transparent_hugepage "madvise" or "always"),
/// one fault maps 2 MB instead of 4 kB (one LPS scan through `headclone batch`: 18,000 page
/// faults instead of 135,000, 2.7–2.85 s instead of 3.5–3.6 s). Blocks beyond it come from the
/// heap's ordinary growth.
void UseOneRetainingHeap();

}  // namespace headclone
