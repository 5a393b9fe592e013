// A progress bar on stderr, updated from worker threads as tiles finish.
#pragma once
#include <atomic>
#include <cstdio>
#include <mutex>

namespace furrow {

class Progress {
 public:
  Progress(bool enabled, long total) : enabled_(enabled), total_(total > 0 ? total : 1) {}
  void tick() {
    if (!enabled_) return;
    const long done = ++done_;
    const int pct = int(100 * done / total_);
    std::lock_guard<std::mutex> lock(mutex_);
    if (pct == shown_) return;
    shown_ = pct;
    const int bar = pct * 40 / 100;
    std::fprintf(stderr, "\rrender [%.*s%*s] %3d%%", bar, "########################################",
                 40 - bar, "", pct);
    if (done == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  long total_;
  std::atomic<long> done_{0};
  std::mutex mutex_;
  int shown_ = -1;
};

}  // namespace furrow
