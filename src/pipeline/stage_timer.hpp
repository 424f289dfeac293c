#pragma once
// Per-stage wall time of a pipeline. Timing needs a fence before and after the stage: free on
// host backends (an OpenMP region ends joined), so there every call is timed; on a device it
// would serialise the launches, so there every stage is timed on every 16th call and its total
// scaled by calls / timed calls. `run.sync_every` overrides the interval.
#include <string>
#include <vector>
#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>
#include "src/pipeline/pipeline.hpp"

namespace mpcflow {
template <class Exec> constexpr int default_sync_every() {
  return Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Exec::memory_space>::accessible ? 1 : 16;
}

class StageTimer {
 public:
  StageTimer(std::vector<std::string> names, int every) : every_(every) {
    for (auto& n : names) times_.push_back({std::move(n)});
    timed_seconds_.assign(times_.size(), 0.0);
  }
  template <class F> void operator()(int k, F&& f) {
    StageTime& st = times_[k];
    if (st.calls++ % every_ != 0) { f(); return; }
    Kokkos::fence();  // on a device, earlier untimed launches may still be queued
    Kokkos::Timer t;
    f();
    Kokkos::fence();
    timed_seconds_[k] += t.seconds();
    st.seconds = timed_seconds_[k] * double(st.calls) / double((st.calls + every_ - 1) / every_);
  }
  // A stage timed by its caller, every call (one that ran beside another stage, on its own thread).
  void add(int k, double seconds) {
    ++times_[k].calls;
    timed_seconds_[k] += seconds;
    times_[k].seconds = timed_seconds_[k];
  }
  const std::vector<StageTime>& times() const { return times_; }

 private:
  int every_;
  std::vector<StageTime> times_;
  std::vector<double> timed_seconds_;  // measured time of the timed calls, per stage
};
}  // namespace mpcflow
