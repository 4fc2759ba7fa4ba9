#pragma once
// Counters an engine advances as it works, for a caller that shows progress
// (the command line on a terminal). Read from another thread for display
// only; no verdict depends on them.
#include <atomic>
#include <cstdint>

namespace cfcert {

struct ProgressCounters {
  std::atomic<std::uint64_t> boxes{0};  // one-step boxes processed
  std::atomic<std::uint64_t> steps{0};  // trace steps taken
  std::atomic<std::uint64_t> cells{0};  // grid cell images computed
  // Parameter regions decided, and their share of the parameter box by
  // verdict in parts per million (certified, violated; the rest unknown).
  std::atomic<std::uint64_t> regions{0};
  std::atomic<std::uint64_t> certified_ppm{0}, violated_ppm{0};
};

inline void count_progress(std::atomic<std::uint64_t> ProgressCounters::*which, ProgressCounters* p,
                           std::uint64_t n) {
  if (p) (p->*which).fetch_add(n, std::memory_order_relaxed);
}

}  // namespace cfcert
