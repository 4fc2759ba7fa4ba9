#pragma once
// One line of progress on standard error while cfcert computes: what is
// being decided, the boxes, steps or cells done, their rate and the time.
// Shown only on a terminal, redrawn in place and cleared when the stage
// ends, so that logs and pipes never see it.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "cfcert/engine/progress.hpp"

namespace cfcert::cli {

class ProgressLine {
 public:
  // Enabled when standard error is a terminal (not TERM=dumb) and `allowed`.
  explicit ProgressLine(bool allowed);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // A new stage ("idm.json: minimum-time-gap, one step"); counts start at 0.
  void stage(const std::string& label);
  // The stage is over: the line is cleared.
  void done();
  // What the engines advance (null when disabled).
  ProgressCounters* counters() { return enabled_ ? &counters_ : nullptr; }

 private:
  void tick();
  void draw(bool clear_only);

  bool enabled_ = false;
  ProgressCounters counters_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread ticker_;
  bool stop_ = false, shown_ = false;
  std::string label_;
  std::uint64_t base_boxes_ = 0, base_steps_ = 0, base_cells_ = 0, base_regions_ = 0, base_certified_ = 0,
                base_violated_ = 0;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace cfcert::cli
