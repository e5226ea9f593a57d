#pragma once
// The benchmarks' drive: a start at rest, then a repeating 40 s pattern of cruises, turns both
// ways and speed changes, duration_s long, near Munich (exact trajectory, plnav/imu).
#include <vector>

#include "plnav/imu/trajectory.hpp"

namespace plnav::bench {

inline Trajectory make_drive(double duration_s) {
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  st.t0_s = 1.4e9;
  using M = ManoeuvreSegment;
  std::vector<M> seg = {M::hold(5.0), M::speed_change(10.0, 8.0)};
  double used = 13.0;
  while (used + 40.0 < duration_s) {
    seg.insert(seg.end(),
               {M::cruise(10.0), M::turn_in(90.0, 8.0), M::cruise(6.0), M::turn_in(-90.0, 8.0),
                M::speed_change(6.0, 4.0), M::speed_change(10.0, 4.0)});
    used += 40.0;
  }
  seg.push_back(M::cruise(duration_s - used + 1.0));
  return Trajectory(st, seg);
}

}  // namespace plnav::bench
