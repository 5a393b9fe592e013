// Open-addressing edge map of the cell complex (edge_map.h).
#include "geometry/edge_map.h"

#include <algorithm>

namespace furrow::geometry {

int64_t EdgeMap::find(uint64_t key) const {
  for (size_t s = slotOf(key);; s = (s + 1) & mask_) {
    const uint64_t k = keys_[s];
    if (k == key) return int64_t(s);
    if (k == kEmpty) return -1;
  }
}

void EdgeMap::list(const Cells& v, std::vector<int32_t>& out) const {
  for (int i = 0; i < std::min(v.n, 2); ++i) out.push_back(v.c[i]);
  if (v.more >= 0)
    for (int32_t c : spill_[size_t(v.more)]) out.push_back(c);
}

void EdgeMap::rehash(size_t capacity) {
  std::vector<uint64_t> keys(capacity, kEmpty);
  std::vector<Cells> vals(capacity);
  shift_ = 64;
  for (size_t c = capacity; c > 1; c >>= 1) --shift_;
  mask_ = capacity - 1;
  for (size_t s = 0; s < keys_.size(); ++s) {
    if (keys_[s] == kEmpty || keys_[s] == kTomb) continue;
    size_t t = slotOf(keys_[s]);
    while (keys[t] != kEmpty) t = (t + 1) & mask_;
    keys[t] = keys_[s];
    vals[t] = vals_[s];
  }
  keys_.swap(keys);
  vals_.swap(vals);
  used_ = live_;
}

void EdgeMap::add(uint64_t key, int32_t cell) {
  int64_t s = find(key);
  if (s < 0) {
    if (2 * (used_ + 1) > keys_.size()) rehash(4 * (live_ + 1) > keys_.size() ? 2 * keys_.size() : keys_.size());
    size_t t = slotOf(key);
    while (keys_[t] != kEmpty && keys_[t] != kTomb) t = (t + 1) & mask_;
    if (keys_[t] == kEmpty) ++used_;
    keys_[t] = key;
    vals_[t] = Cells{};
    ++live_;
    s = int64_t(t);
  }
  Cells& v = vals_[size_t(s)];
  if (v.n < 2) {
    v.c[v.n] = cell;
  } else {
    if (v.more < 0) {
      if (freeSpill_.empty()) {
        v.more = int32_t(spill_.size());
        spill_.emplace_back();
      } else {
        v.more = freeSpill_.back();
        freeSpill_.pop_back();
      }
    }
    spill_[size_t(v.more)].push_back(cell);
  }
  ++v.n;
}

void EdgeMap::erase(uint64_t key) {
  const int64_t s = find(key);
  if (s < 0) return;
  Cells& v = vals_[size_t(s)];
  if (v.more >= 0) {
    spill_[size_t(v.more)].clear();
    freeSpill_.push_back(v.more);
  }
  keys_[size_t(s)] = kTomb;
  v = Cells{};
  --live_;
}

void EdgeMap::remove(uint64_t key, int32_t cell) {
  const int64_t s = find(key);
  if (s < 0) return;
  Cells& v = vals_[size_t(s)];
  if (v.n == 1) {
    if (v.c[0] == cell) erase(key);
    return;
  }
  if (v.n == 2 && v.more < 0) {
    if (v.c[0] == cell) v.c[0] = v.c[1];
    else if (v.c[1] != cell) return;
    v.c[1] = -1;
    v.n = 1;
    return;
  }
  // Spilled: rebuild the list without the first occurrence of `cell`.
  std::vector<int32_t> all;
  list(v, all);
  const auto it = std::find(all.begin(), all.end(), cell);
  if (it == all.end()) return;
  all.erase(it);
  std::vector<int32_t>& sp = spill_[size_t(v.more)];
  sp.clear();
  v.c[0] = all[0];
  v.c[1] = all[1];
  for (size_t i = 2; i < all.size(); ++i) sp.push_back(all[i]);
  v.n = int32_t(all.size());
  if (sp.empty()) {
    freeSpill_.push_back(v.more);
    v.more = -1;
  }
}

std::vector<uint64_t> EdgeMap::sortedKeys() const {
  std::vector<uint64_t> out;
  out.reserve(live_);
  for (uint64_t k : keys_)
    if (k != kEmpty && k != kTomb) out.push_back(k);
  std::sort(out.begin(), out.end());
  return out;
}

size_t EdgeMap::bytes() const {
  size_t b = keys_.capacity() * sizeof(uint64_t) + vals_.capacity() * sizeof(Cells);
  for (const auto& s : spill_) b += s.capacity() * sizeof(int32_t) + sizeof(s);
  return b;
}

}  // namespace furrow::geometry
