// The kernel's cost of touching fresh anonymous memory (issue 20 item 8): maps MB MiB, optionally
// marked for transparent huge pages, writes one byte per 4 KiB page and prints the user and
// system CPU time and the page faults of that first touch. plnav fuse's 10 h run touches ~0.8
// GiB of new memory (IMU samples and batch); on this 2-core VM its system time grew ~60x from
// the 1 h run while the user time grew ~9.4x: this separates the kernel's (and the host's) part
// from plnav's code. Prints figures; not a test.
//
// Usage: bench_first_touch MB [huge=0|1]
#include <cstdio>
#include <cstdlib>
#include <string>

#include <sys/mman.h>
#include <sys/resource.h>

namespace {

double seconds(const timeval& tv) {
  return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_first_touch MB [huge=0|1]\n");
    return 2;
  }
  const size_t bytes = static_cast<size_t>(std::atol(argv[1])) << 20;
  const bool huge = argc > 2 && std::string(argv[2]) == "huge=1";
  void* m = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (m == MAP_FAILED) {
    std::perror("mmap");
    return 1;
  }
#ifdef MADV_HUGEPAGE
  if (huge) madvise(m, bytes, MADV_HUGEPAGE);
#endif
  auto* p = static_cast<volatile char*>(m);
  rusage a{}, b{};
  getrusage(RUSAGE_SELF, &a);
  for (size_t i = 0; i < bytes; i += 4096)
    p[i] = 1;
  getrusage(RUSAGE_SELF, &b);
  std::printf("%s MiB, huge pages %s: user %.3f s, sys %.3f s, %ld page faults\n", argv[1],
              huge ? "asked" : "not asked", seconds(b.ru_utime) - seconds(a.ru_utime),
              seconds(b.ru_stime) - seconds(a.ru_stime), b.ru_minflt - a.ru_minflt);
  munmap(m, bytes);
  return 0;
}
