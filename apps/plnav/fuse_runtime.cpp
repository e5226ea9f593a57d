// plnav fuse's allocator policy for large runs (fuse_runtime.hpp).
#include "fuse_runtime.hpp"

#include <algorithm>
#include <filesystem>
#include <string>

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

/// The allocator policy of this process, for a run that holds ~10^6-10^7 IMU samples and solves
/// a problem of ~100 MB-1 GB (glibc only; other C libraries keep theirs, and no result changes):
/// - glibc serves every block above its mmap threshold (128 KiB at start, raised only when such
///   a block is freed) with a fresh mmap, so each of the solver's per-iteration buffers
///   (Jacobian, CHOLMOD workspaces) was page-faulted in again and unmapped when freed. Blocks
///   below 32 MiB (glibc's maximum threshold) now stay on the heap, and freed heap memory up to
///   the pad is kept for reuse rather than returned (~23k fewer page faults on the 1 h batch).
/// - The heap grows by at least `pad_bytes` of address space at a time (not memory: untouched
///   pages are never resident), so one madvise covers the IMU samples and the solver's buffers
///   with huge pages, and a block above the mmap threshold that fits in that pad (the IMU
///   vector) is carved from the heap instead of a fresh, unadvised mmap. The pad follows the
///   input (fuse_heap_pad_bytes): a fixed 256 MiB held the 1 h run (40 MB of samples, 40 MiB of
///   batch) but not the 10 h one, whose 403 MB sample vector and half of its batch then took
///   4 KiB pages (137k page faults against 141 at 1 h; 10 h cost 13.0x the 1 h in CPU).
void tune_memory_for_large_runs(size_t pad_bytes) {
#if defined(__GLIBC__)
  const int pad = static_cast<int>(pad_bytes);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, pad);
  mallopt(M_TOP_PAD, pad);
#else
  (void)pad_bytes;
#endif
  advise_huge_pages_on_heap();
}

/// A text IMU line of ~140 bytes becomes a 56-byte sample and ~55 bytes of batch per sample at
/// 200 Hz and 1 Hz nodes, so the file size bounds what the run allocates; at least 256 MiB, at
/// most 1.5 GiB (mallopt takes an int; beyond it the heap grows in 1.5 GiB steps, the later
/// ones without huge pages).
size_t fuse_heap_pad_bytes(const std::string& imu_file) {
  constexpr size_t kMinPad = size_t{256} << 20, kMaxPad = size_t{3} << 29;
  std::error_code ec;
  const auto size = std::filesystem::file_size(imu_file, ec);
  if (ec) return kMinPad;
  return std::clamp(static_cast<size_t>(size), kMinPad, kMaxPad);
}

}  // namespace plnav::cli
