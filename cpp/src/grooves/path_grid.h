// Uniform grid over the groove paths in UV space (paper section 4.1): each
// cell lists the ids of the path pieces whose bounds overlap it. Only paths are stored,
// not groove geometry, so editing profiles never rebuilds the grid. The
// lists and their offsets are 16-bit where the surface's ids and entry
// count fit (core/index_array.h), each chosen per surface.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/index_array.h"
#include "core/vec.h"

namespace furrow {

// The UV bounds of one piece, named by its id (what the grid lists).
struct PieceBounds {
  Vec2d lo, hi;
  uint32_t id = 0;
};

// floor(x) as a cell index, clamped to +-1e15 (NaN to +1e15) so that the
// conversion is defined; differences of two such indices fit in a long.
inline long clampedCell(double x) {
  const double k = std::floor(x);
  return k < 1e15 ? (k > -1e15 ? long(k) : -1000000000000000L) : 1000000000000000L;
}

class PathGrid {
 public:
  // resolution (0, 0) = automatic from piece count and extent. With
  // repeat the grid spans exactly one UV tile [0, 1]^2; otherwise the
  // pieces' bounds and `extra` (the procedural arrays' copies, which the
  // grid does not list but whose extent bounds 4.1's enlargements and 5.1's
  // region).
  void build(const std::vector<PieceBounds>& pieces, int resU, int resV, bool repeat,
             const std::vector<PieceBounds>& extra = {});

  int resU() const { return nu_; }
  int resV() const { return nv_; }
  Vec2d origin() const { return lo_; }
  Vec2d cellSize() const { return cell_; }
  bool repeat() const { return repeat_; }

  // Calls visit(pieceIndex, shift) for each piece listed in the cells on the
  // BOUNDARY of the UV box [lo, hi], section 4.1: grooves are rarely shorter
  // than a footprint, so the boundary finds every path that crosses the box.
  // All cells of the box are visited when it is at most two cells wide, or
  // when it reaches past the grid (paths may then lie wholly inside it).
  // With repeat, cells outside the tile wrap and shift is the tile's UV
  // offset. A piece may be visited more than once. wholeBox visits every
  // cell of the box: section 5 needs the short pieces (scratches, joints)
  // that lie wholly inside it.
  template <class Visit>
  void visitBoxBoundary(Vec2d lo, Vec2d hi, Visit&& visit, bool wholeBox = false) const;

  size_t memoryBytes() const { return cellStart_.memoryBytes() + items_.memoryBytes(); }
  // Whether the piece lists / their offsets take 32 bits an entry.
  bool wideItems() const { return items_.wide(); }
  bool wideOffsets() const { return cellStart_.wide(); }

 private:
  template <class Visit>
  void visitCell(long i, long j, Visit& visit) const;

  int nu_ = 0, nv_ = 0;
  Vec2d lo_, cell_{1, 1};
  bool repeat_ = false;
  IndexArray cellStart_;  // CSR: items_[cellStart_[c] .. cellStart_[c+1])
  IndexArray items_;
};

template <class Visit>
void PathGrid::visitCell(long i, long j, Visit& visit) const {
  Vec2d shift;
  if (repeat_) {
    const long wi = ((i % nu_) + nu_) % nu_, wj = ((j % nv_) + nv_) % nv_;
    shift = {double((i - wi) / nu_), double((j - wj) / nv_)};
    i = wi;
    j = wj;
  } else if (i < 0 || j < 0 || i >= nu_ || j >= nv_) {
    return;
  }
  const size_t c = size_t(j) * size_t(nu_) + size_t(i);
  items_.forEach(cellStart_[c], cellStart_[c + 1], [&](uint32_t id) { visit(id, shift); });
}

template <class Visit>
void PathGrid::visitBoxBoundary(Vec2d lo, Vec2d hi, Visit&& visit, bool wholeBox) const {
  if (nu_ == 0 || nv_ == 0) return;
  // Clamped before the conversion to long: a box far off the grid (huge
  // footprints at grazing, large UV offsets) would overflow it (undefined
  // behaviour); +-1e15 cells are off any grid (docs/numerics.md).
  auto cellOf = [](double x, double o, double c) { return clampedCell((x - o) / c); };
  long i0 = cellOf(lo.x, lo_.x, cell_.x), i1 = cellOf(hi.x, lo_.x, cell_.x);
  long j0 = cellOf(lo.y, lo_.y, cell_.y), j1 = cellOf(hi.y, lo_.y, cell_.y);
  bool clipped = false;
  if (repeat_) {  // a box wider than a tile sees every cell of the tile
    if (i1 - i0 >= nu_) { i0 = 0; i1 = nu_ - 1; clipped = true; }
    if (j1 - j0 >= nv_) { j0 = 0; j1 = nv_ - 1; clipped = true; }
  } else {  // clip to the grid so huge boxes cost no more than the grid
    if (i1 < 0 || j1 < 0 || i0 >= nu_ || j0 >= nv_) return;
    clipped = i0 < 0 || j0 < 0 || i1 >= nu_ || j1 >= nv_;
    i0 = std::max(i0, 0L); j0 = std::max(j0, 0L);
    i1 = std::min(i1, long(nu_) - 1); j1 = std::min(j1, long(nv_) - 1);
  }
  if (wholeBox || clipped || i1 - i0 < 2 || j1 - j0 < 2) {
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) visitCell(i, j, visit);
    return;
  }
  for (long i = i0; i <= i1; ++i) {
    visitCell(i, j0, visit);
    visitCell(i, j1, visit);
  }
  for (long j = j0 + 1; j < j1; ++j) {
    visitCell(i0, j, visit);
    visitCell(i1, j, visit);
  }
}

}  // namespace furrow
