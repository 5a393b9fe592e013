// Progress on stderr, updated from worker threads as tiles finish: a bar
// for terminals, or husk's "ALF_PROGRESS n%" lines that farm log parsers
// (Tractor, Deadline, OpenCue) read.
#pragma once
#include <atomic>
#include <cstdio>
#include <mutex>

namespace furrow {

class Progress {
 public:
  Progress(bool enabled, bool alf, long total)
      : enabled_(enabled || alf), alf_(alf), total_(total > 0 ? total : 1) {}
  void tick() {
    if (!enabled_) return;
    const long done = ++done_;
    const int pct = int(100 * done / total_);
    std::lock_guard<std::mutex> lock(mutex_);
    if (pct == shown_) return;
    shown_ = pct;
    if (alf_) {
      std::fprintf(stderr, "ALF_PROGRESS %d%%\n", pct);
      std::fflush(stderr);
      return;
    }
    const int bar = pct * 40 / 100;
    std::fprintf(stderr, "\rrender [%.*s%*s] %3d%%", bar, "########################################",
                 40 - bar, "", pct);
    if (done == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_, alf_;
  long total_;
  std::atomic<long> done_{0};
  std::mutex mutex_;
  int shown_ = -1;
};

}  // namespace furrow
