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
    double wall_s = 0.0, user_s = 0.0, sys_s = 0.0;
    long minor_faults = 0;
    Sample operator-(const Sample& o) const {
      return {wall_s - o.wall_s, user_s - o.user_s, sys_s - o.sys_s, minor_faults - o.minor_faults};
    }
    Sample operator+(const Sample& o) const {
      return {wall_s + o.wall_s, user_s + o.user_s, sys_s + o.sys_s, minor_faults + o.minor_faults};
    }
  };
  static Sample now() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto sec = [](const timeval& tv) { return tv.tv_sec + 1e-6 * tv.tv_usec; };
    return {
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(),
        sec(u.ru_utime), sec(u.ru_stime), u.ru_minflt};
  }
  static void print(const char* name, const Sample& d) {
    std::cerr << fmt::format(
        "plnav fuse: timing: {:<19} wall {:.3f} s, CPU {:.3f} s, {} page faults (user {:.3f} s, "
        "sys {:.3f} s)\n",
        name, d.wall_s, d.user_s + d.sys_s, d.minor_faults, d.user_s, d.sys_s);
  }
  bool on_;
  Sample last_, total_;
};

/// Marks the heap grown since the last call for transparent huge pages (best effort; glibc).
void advise_huge_pages_on_heap();
/// mallopt thresholds for a run of ~10^6-10^7 IMU samples and a ~100 MB-1 GB solve with a heap
/// pad of pad_bytes, then advise_huge_pages_on_heap (glibc only; fuse_runtime.cpp says why).
void tune_memory_for_large_runs(size_t pad_bytes);
/// The heap pad for a run whose IMU file is imu_file: its size, within [256 MiB, 1.5 GiB].
size_t fuse_heap_pad_bytes(const std::string& imu_file);

}  // namespace plnav::cli
