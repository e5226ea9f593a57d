#pragma once
/// @file fuse_runtime.hpp
/// The process side of `plnav fuse`: --timing's per-stage wall/CPU clock and the allocator
/// policy for large runs (no result depends on either).

#include <chrono>
#include <iostream>

#include <fmt/format.h>
#include <sys/resource.h>

namespace plnav::cli {

/// --timing: wall and process CPU time (user + sys, all threads) and minor page faults of each
/// stage of a run, so the I/O around the solver can be told apart from the solve on a machine
/// shared with other jobs (wall alone then measures the other jobs too).
class StageClock {
 public:
  explicit StageClock(bool on) : on_(on), last_(now()) {}
  /// Prints the time since the previous stage ended and starts the next one.
  void stage(const char* name) {
    if (!on_) return;
    const Sample t = now();
    print(name, t - last_);
    total_ = total_ + (t - last_);
    last_ = t;
  }
  void total() const {
    if (on_) print("total (after start)", total_);
  }

 private:
  struct Sample {
    double wall_s = 0.0, cpu_s = 0.0;
    long minor_faults = 0;
    Sample operator-(const Sample& o) const {
      return {wall_s - o.wall_s, cpu_s - o.cpu_s, minor_faults - o.minor_faults};
    }
    Sample operator+(const Sample& o) const {
      return {wall_s + o.wall_s, cpu_s + o.cpu_s, minor_faults + o.minor_faults};
    }
  };
  static Sample now() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto sec = [](const timeval& tv) { return tv.tv_sec + 1e-6 * tv.tv_usec; };
    return {
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(),
        sec(u.ru_utime) + sec(u.ru_stime), u.ru_minflt};
  }
  static void print(const char* name, const Sample& d) {
    std::cerr << fmt::format(
        "plnav fuse: timing: {:<19} wall {:.3f} s, CPU {:.3f} s, {} page faults\n", name, d.wall_s,
        d.cpu_s, d.minor_faults);
  }
  bool on_;
  Sample last_, total_;
};

/// Marks the heap grown since the last call for transparent huge pages (best effort; glibc).
void advise_huge_pages_on_heap();
/// mallopt thresholds for a run of ~10^6 IMU samples and a ~100 MB solve, then
/// advise_huge_pages_on_heap (glibc only; fuse_runtime.cpp says why).
void tune_memory_for_large_runs();

}  // namespace plnav::cli
