// Open-addressing edge map of the cell complex (edge_map.h).
#include "geometry/edge_map.h"

namespace furrow::geometry {

int EdgeMap::cellCount(const Slot& s) const {
  if (s.c0 < 0) return 0;
  if (s.c1 == -1) return 1;
  return s.c1 >= 0 ? 2 : 1 + int(spill_[size_t(-2 - s.c1)].size());
}

int64_t EdgeMap::find(uint64_t key) const {
  for (size_t s = slotOf(key);; s = (s + 1) & mask_) {
    const uint64_t k = slots_[s].key;
    if (k == key) return int64_t(s);
    if (k == kEmpty) return -1;
  }
}

void EdgeMap::list(const Slot& v, std::vector<int32_t>& out) const {
  out.push_back(v.c0);
  if (v.c1 >= 0) out.push_back(v.c1);
  else if (v.c1 <= -2)
    for (int32_t c : spill_[size_t(-2 - v.c1)]) out.push_back(c);
}

void EdgeMap::rehash(size_t capacity) {
  std::vector<Slot> slots(capacity);
  shift_ = 64;
  for (size_t c = capacity; c > 1; c >>= 1) --shift_;
  mask_ = capacity - 1;
  for (const Slot& s : slots_) {
    if (s.key == kEmpty || s.key == kTomb) continue;
    size_t t = slotOf(s.key);
    while (slots[t].key != kEmpty) t = (t + 1) & mask_;
    slots[t] = s;
  }
  peak_ = std::max(peak_, currentBytes() + slots.capacity() * sizeof(Slot));  // old and new
  slots_.swap(slots);
  used_ = live_;
}

void EdgeMap::add(uint64_t key, int32_t cell) {
  int64_t s = find(key);
  if (s < 0) {
    if ((used_ + 1) * 8 > slots_.size() * 5) {  // over 5/8 full: purge tombstones, grow
      size_t capacity = slots_.size();        // so that the live edges fill at most half
      while ((live_ + 1) * 2 > capacity) capacity *= 2;
      rehash(capacity);
      notePeak();
    }
    size_t t = slotOf(key);
    while (slots_[t].key != kEmpty && slots_[t].key != kTomb) t = (t + 1) & mask_;
    if (slots_[t].key == kEmpty) ++used_;
    slots_[t] = Slot{key, cell, -1};
    ++live_;
    return;
  }
  Slot& v = slots_[size_t(s)];
  if (v.c1 == -1) {
    v.c1 = cell;
  } else if (v.c1 >= 0) {  // a third cell: the second and later ones spill
    int32_t k;
    if (freeSpill_.empty()) {
      k = int32_t(spill_.size());
      spill_.emplace_back();
    } else {
      k = freeSpill_.back();
      freeSpill_.pop_back();
    }
    spill_[size_t(k)] = {v.c1, cell};
    v.c1 = -2 - k;
    notePeak();
  } else {
    spill_[size_t(-2 - v.c1)].push_back(cell);
  }
}

void EdgeMap::erase(uint64_t key) {
  const int64_t s = find(key);
  if (s < 0) return;
  Slot& v = slots_[size_t(s)];
  if (v.c1 <= -2) {
    spill_[size_t(-2 - v.c1)].clear();
    freeSpill_.push_back(-2 - v.c1);
  }
  v = Slot{kTomb, -1, -1};
  --live_;
}

void EdgeMap::remove(uint64_t key, int32_t cell) {
  const int64_t s = find(key);
  if (s < 0) return;
  Slot& v = slots_[size_t(s)];
  if (v.c1 == -1) {
    if (v.c0 == cell) erase(key);
    return;
  }
  if (v.c1 >= 0) {
    if (v.c0 == cell) v.c0 = v.c1;
    else if (v.c1 != cell) return;
    v.c1 = -1;
    return;
  }
  // Spilled: the list without the first occurrence of `cell`.
  std::vector<int32_t> all;
  list(v, all);
  const auto it = std::find(all.begin(), all.end(), cell);
  if (it == all.end()) return;
  all.erase(it);
  const int32_t k = -2 - v.c1;
  std::vector<int32_t>& sp = spill_[size_t(k)];
  v.c0 = all[0];
  if (all.size() == 2) {
    v.c1 = all[1];
    sp.clear();
    freeSpill_.push_back(k);
  } else {
    sp.assign(all.begin() + 1, all.end());
  }
}

std::vector<uint64_t> EdgeMap::sortedKeys() const {
  std::vector<uint64_t> out;
  out.reserve(live_);
  for (const Slot& s : slots_)
    if (s.key != kEmpty && s.key != kTomb) out.push_back(s.key);
  std::sort(out.begin(), out.end());
  return out;
}

void EdgeMap::shrink() {
  size_t capacity = 1024;
  while (live_ * 2 > capacity) capacity *= 2;
  if (capacity < slots_.size()) rehash(capacity);
}

void EdgeMap::reserve(size_t edges) {
  size_t capacity = slots_.size();
  while (edges * 2 > capacity) capacity *= 2;
  if (capacity > slots_.size()) rehash(capacity);
}

size_t EdgeMap::currentBytes() const {
  size_t b = slots_.capacity() * sizeof(Slot) + spill_.capacity() * sizeof(spill_[0]) +
             freeSpill_.capacity() * sizeof(int32_t);
  for (const auto& s : spill_) b += s.capacity() * sizeof(int32_t);
  return b;
}

}  // namespace furrow::geometry
