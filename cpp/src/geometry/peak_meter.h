// The geometry builder's memory at its largest (GeometryInfo::peakBytes):
// `live` sums the capacities of every structure alive in the build, and
// each phase notes it, plus its own scratch, where that is largest; a note
// also restarts the edge map's high-water mark (its rehashes hold two
// tables at once), so each note counts what happened since the last.
#pragma once
#include <algorithm>
#include <cstddef>
#include <functional>
#include <utility>

namespace furrow::geometry {

class PeakMeter {
 public:
  PeakMeter(std::function<size_t()> live, std::function<void()> restart)
      : live_(std::move(live)), restart_(std::move(restart)) {}
  void note(size_t scratch = 0) {
    peak_ = std::max(peak_, live_() + scratch);
    restart_();
  }
  size_t peak() const { return peak_; }

 private:
  std::function<size_t()> live_;
  std::function<void()> restart_;
  size_t peak_ = 0;
};

}  // namespace furrow::geometry
