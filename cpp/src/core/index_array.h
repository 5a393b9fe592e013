// An array of unsigned indices stored in 16 bits when every one of them
// fits, else in 32 (chosen once, when it is filled): the path grid's lists
// name pieces, and most surfaces have fewer than 65536 of them, so half
// the bytes carry the same indices (the representation's memory, paper
// Table 1). Reads branch once per run, not per entry (forEach).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace furrow {

class IndexArray {
 public:
  // The values v[0, n), each below 2^32; narrow storage iff all < 2^16.
  void assign(const std::vector<uint32_t>& v) {
    wide_ = false;
    for (uint32_t x : v) wide_ = wide_ || x > 0xffffu;
    narrowValues_.clear();
    wideValues_.clear();
    if (wide_) {
      wideValues_ = v;
    } else {
      narrowValues_.assign(v.begin(), v.end());
    }
  }
  uint32_t operator[](size_t i) const { return wide_ ? wideValues_[i] : narrowValues_[i]; }
  size_t size() const { return wide_ ? wideValues_.size() : narrowValues_.size(); }
  bool wide() const { return wide_; }
  // fn(value) for the entries [first, end), in order.
  template <class Fn>
  void forEach(size_t first, size_t end, Fn&& fn) const {
    if (wide_) {
      for (size_t k = first; k < end; ++k) fn(wideValues_[k]);
    } else {
      for (size_t k = first; k < end; ++k) fn(uint32_t(narrowValues_[k]));
    }
  }
  size_t memoryBytes() const {
    return narrowValues_.size() * sizeof(uint16_t) + wideValues_.size() * sizeof(uint32_t);
  }

 private:
  bool wide_ = false;
  std::vector<uint16_t> narrowValues_;
  std::vector<uint32_t> wideValues_;
};

}  // namespace furrow
