// plnav fuse's allocator policy for large runs (fuse_runtime.hpp).
#include "fuse_runtime.hpp"

#include <cstdint>
#include <cstdlib>
#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace plnav::cli {

/// Heap growth since the last call (from an address in the heap up to the break) is marked for
/// transparent huge pages, where the kernel grants them on request (THP "madvise" mode, the
/// Debian default): the run touches ~150 MB, i.e. ~35k 4 KiB page faults, each a trap that costs
/// ~4 us in a VM, against ~100 faults of 2 MiB. Virtual address layout and results are unchanged.
void advise_huge_pages_on_heap() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  // 1 MiB is below the mmap threshold set below, so the block (and any heap growth it causes,
  // at least M_TOP_PAD) comes from the brk heap that the solver's buffers also use.
  void* probe = std::malloc(1 << 20);
  if (!probe) return;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto from = (reinterpret_cast<std::uintptr_t>(probe) + page - 1) & ~(page - 1);
  const auto to = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::free(probe);
  // Best effort: with THP off (or "never") madvise fails or does nothing, and the run is as
  // before.
  if (to > from) madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE);
#endif
}

/// The allocator policy of this process, for a run that holds ~10^6 IMU samples and solves a
/// problem of ~100 MB (glibc only; other C libraries keep theirs, and no result changes):
/// - glibc serves every block above its mmap threshold (128 KiB at start, raised only when such
///   a block is freed) with a fresh mmap, so each of the solver's per-iteration buffers
///   (Jacobian, CHOLMOD workspaces) was page-faulted in again and unmapped when freed. Blocks
///   below 32 MiB (glibc's maximum threshold) now stay on the heap, and freed heap memory up to
///   256 MiB is kept for reuse rather than returned (~23k fewer page faults on the 1 h batch).
/// - The heap grows by at least 256 MiB of address space at a time (not memory: untouched pages
///   are never resident), so one madvise covers the solver's buffers with huge pages.
void tune_memory_for_large_runs() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 256 << 20);
#endif
  advise_huge_pages_on_heap();
}

}  // namespace plnav::cli
