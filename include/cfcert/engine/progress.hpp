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
};

inline void count_progress(std::atomic<std::uint64_t> ProgressCounters::*which, ProgressCounters* p,
                           std::uint64_t n) {
  if (p) (p->*which).fetch_add(n, std::memory_order_relaxed);
}

}  // namespace cfcert
