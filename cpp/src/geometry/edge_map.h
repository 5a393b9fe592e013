// Edge -> live cells of the cell complex (cell_complex.h), keyed by the
// two vertex ids (smaller first). Open addressing in flat arrays (no node
// per edge): a cell split or merge touches a handful of edges, and the
// complex of a large floor has millions. An edge has one or two cells on a
// manifold mesh; more (a non-manifold base mesh) spill into a side list.
// Cells keep the order they were added in (walls orient by it). A slot is
// 16 bytes and the table at most 5/8 full (tombstones included), at least
// 1/4 live after it grows.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace furrow::geometry {

inline uint64_t edgeKey(int32_t a, int32_t b) {
  return a < b ? (uint64_t(uint32_t(a)) << 32) | uint32_t(b)
               : (uint64_t(uint32_t(b)) << 32) | uint32_t(a);
}
inline int32_t keyFirst(uint64_t k) { return int32_t(k >> 32); }
inline int32_t keySecond(uint64_t k) { return int32_t(k & 0xffffffffu); }

class EdgeMap {
 public:
  EdgeMap() { rehash(1024); }

  // Number of cells on edge `key` (0: no such edge).
  int count(uint64_t key) const {
    const int64_t s = find(key);
    return s < 0 ? 0 : cellCount(slots_[size_t(s)]);
  }
  // The cells on edge `key` into out (cleared first).
  void cells(uint64_t key, std::vector<int32_t>& out) const {
    out.clear();
    const int64_t s = find(key);
    if (s >= 0) list(slots_[size_t(s)], out);
  }
  void add(uint64_t key, int32_t cell);
  void remove(uint64_t key, int32_t cell);  // erases the edge when it has no cell left
  void erase(uint64_t key);
  bool contains(uint64_t key) const { return find(key) >= 0; }
  // Every edge key, ascending (a deterministic order to walk them in).
  std::vector<uint64_t> sortedKeys() const;
  size_t size() const { return live_; }
  // Rehash into the smallest table that holds the live edges at most half
  // full (after a phase that removed many).
  void shrink();
  // Room for `edges` live edges without a rehash (the table at most half full).
  void reserve(size_t edges);
  // The largest size since resetPeak(), a rehash's old and new tables
  // counted together (both are alive while it copies).
  size_t bytes() const { return std::max(peak_, currentBytes()); }
  void resetPeak() const { peak_ = 0; }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t(0), kTomb = ~uint64_t(0) - 1;
  // 16 bytes: the key and the first two cells. c1 == -1: one cell; c1 <=
  // -2: the edge has more than two (non-manifold), cells 2.. are in
  // spill_[-2 - c1] with the second one first.
  struct Slot {
    uint64_t key = kEmpty;
    int32_t c0 = -1, c1 = -1;
  };
  int cellCount(const Slot& s) const;
  size_t slotOf(uint64_t key) const { return size_t((key * 0x9E3779B97F4A7C15ull) >> shift_); }
  int64_t find(uint64_t key) const;
  void list(const Slot& v, std::vector<int32_t>& out) const;
  void rehash(size_t capacity);
  size_t currentBytes() const;
  void notePeak() { peak_ = std::max(peak_, currentBytes()); }

  std::vector<Slot> slots_;
  std::vector<std::vector<int32_t>> spill_;
  std::vector<int32_t> freeSpill_;
  size_t live_ = 0, used_ = 0, mask_ = 0;
  mutable size_t peak_ = 0;
  int shift_ = 0;
};

}  // namespace furrow::geometry
