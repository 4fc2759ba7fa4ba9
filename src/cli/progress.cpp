#include "progress.hpp"

#include <algorithm>

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "cfcert/io/readable.hpp"

namespace cfcert::cli {

namespace {

// A stage shorter than this shows nothing (no flicker); then a redraw per period.
constexpr auto quiet_start = std::chrono::milliseconds(400);
constexpr auto redraw_period = std::chrono::milliseconds(250);

bool stderr_is_terminal() {
  if (!isatty(STDERR_FILENO)) return false;
  const char* term = std::getenv("TERM");
  return !(term && std::strcmp(term, "dumb") == 0);
}

std::size_t terminal_width() {
  winsize w{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 10) return w.ws_col;
  return 80;
}

// 1234567 -> "1,234,567"
std::string grouped(std::uint64_t n) {
  std::string s = std::to_string(n), out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

}  // namespace

ProgressLine::ProgressLine(bool allowed) : enabled_(allowed && stderr_is_terminal()) {
  if (enabled_) ticker_ = std::thread([this] { tick(); });
}

ProgressLine::~ProgressLine() {
  if (!enabled_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  ticker_.join();
  done();
}

void ProgressLine::stage(const std::string& label) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  label_ = label;
  base_boxes_ = counters_.boxes.load(std::memory_order_relaxed);
  base_steps_ = counters_.steps.load(std::memory_order_relaxed);
  base_cells_ = counters_.cells.load(std::memory_order_relaxed);
  base_regions_ = counters_.regions.load(std::memory_order_relaxed);
  base_certified_ = counters_.certified_ppm.load(std::memory_order_relaxed);
  base_violated_ = counters_.violated_ppm.load(std::memory_order_relaxed);
  started_ = std::chrono::steady_clock::now();
}

void ProgressLine::done() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  label_.clear();
  draw(true);
}

void ProgressLine::tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, redraw_period);
    if (stop_ || label_.empty()) continue;
    if (std::chrono::steady_clock::now() - started_ < quiet_start) continue;
    draw(false);
  }
}

// Called with mutex_ held.
void ProgressLine::draw(bool clear_only) {
  if (clear_only) {
    if (shown_) std::fputs("\r\x1b[K", stderr), std::fflush(stderr);
    shown_ = false;
    return;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  std::string line = label_;
  auto part = [&](std::uint64_t now, std::uint64_t base, const char* one, const char* many) {
    const std::uint64_t n = now - base;
    if (n == 0) return;
    line += ", " + grouped(n) + " " + (n == 1 ? one : many);
    if (seconds > 0) line += " (" + grouped(static_cast<std::uint64_t>(n / seconds)) + "/s)";
  };
  part(counters_.regions.load(std::memory_order_relaxed), base_regions_, "region", "regions");
  if (counters_.regions.load(std::memory_order_relaxed) != base_regions_) {
    // The share of the parameter box decided so far, by verdict.
    const double c = static_cast<double>(counters_.certified_ppm.load(std::memory_order_relaxed) - base_certified_) / 1e4;
    const double v = static_cast<double>(counters_.violated_ppm.load(std::memory_order_relaxed) - base_violated_) / 1e4;
    line += ", certified/violated/unknown " + readable(c, 2) + "/" + readable(v, 2) + "/" +
            readable(std::max(0.0, 100 - c - v), 2) + "%";
  } else {  // the regions' boxes would crowd the line
    part(counters_.boxes.load(std::memory_order_relaxed), base_boxes_, "box", "boxes");
    part(counters_.steps.load(std::memory_order_relaxed), base_steps_, "step", "steps");
    part(counters_.cells.load(std::memory_order_relaxed), base_cells_, "cell", "cells");
  }
  line += ", " + readable(seconds, 2) + " s";
  const std::size_t width = terminal_width() - 1;
  if (line.size() > width) line = line.substr(0, width - 3) + "...";
  std::fputs(("\r\x1b[K" + line).c_str(), stderr);
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace cfcert::cli
