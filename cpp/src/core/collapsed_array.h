// An array that collapses to a single value when all its entries are equal:
// most groove sets share one profile, one curve type and unit scales, and
// storing those per path or per vertex would be most of the representation.
#pragma once
#include <algorithm>
#include <vector>

namespace furrow {

template <class T>
class CollapsedArray {
 public:
  void push_back(const T& v) { values_.push_back(v); }
  // Keep one value if every entry equals the first; call once, after filling.
  void collapse() {
    if (values_.size() > 1 &&
        std::all_of(values_.begin(), values_.end(), [&](const T& v) { return v == values_[0]; }))
      values_.resize(1);
  }
  const T& operator[](size_t i) const { return values_[values_.size() == 1 ? 0 : i]; }
  size_t memoryBytes() const { return values_.size() * sizeof(T); }

 private:
  std::vector<T> values_;
};

}  // namespace furrow
