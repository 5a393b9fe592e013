#include "grooves/path_grid.h"

#include <algorithm>
#include <cmath>

namespace furrow {
namespace {

// Cells a piece's bounds cover in a grid of nu x nv cells over [lo, lo + size].
double cellsCovered(const PieceBounds& pc, const Vec2d& lo, const Vec2d& size, int nu, int nv) {
  const Vec2d a = pc.lo, b = pc.hi;
  const double cu = size.x / nu, cv = size.y / nv;
  const double iu = std::floor((b.x - lo.x) / cu) - std::floor((a.x - lo.x) / cu) + 1;
  const double iv = std::floor((b.y - lo.y) / cv) - std::floor((a.y - lo.y) / cv) + 1;
  return std::min(iu, double(nu)) * std::min(iv, double(nv));
}

// Automatic resolution (paper 4.1 leaves it open): among power-of-two
// grids, the one minimising the mean pieces per cell (lookup work) plus a
// memory term (cells and list entries per piece). Anisotropic grids win for
// families of parallel grooves: 250 grooves along v get 256 x 1 cells, so a
// lookup meets about one path and the grid costs ~2 KB.
void autoResolution(const std::vector<PieceBounds>& pieces, const Vec2d& lo, const Vec2d& size,
                    int& resU, int& resV) {
  constexpr double kMemoryWeight = 0.1;
  const double n = double(std::max<size_t>(1, pieces.size()));
  double best = INFINITY;
  resU = resV = 1;
  for (int nu = 1; nu <= 4096; nu *= 2)
    for (int nv = 1; nv <= 4096; nv *= 2) {
      const double cells = double(nu) * double(nv);
      if (cells > 4 * n + 16) continue;
      double items = 0;
      for (const PieceBounds& pc : pieces) items += cellsCovered(pc, lo, size, nu, nv);
      const double cost = items / cells + kMemoryWeight * (cells + items) / n;
      if (cost < best) {
        best = cost;
        resU = nu;
        resV = nv;
      }
    }
}

}  // namespace

void PathGrid::build(const std::vector<PieceBounds>& pieces, int resU, int resV, bool repeat,
                     const std::vector<PieceBounds>& extra) {
  repeat_ = repeat;
  Vec2d lo{0, 0}, hi{1, 1};
  if (!repeat && !(pieces.empty() && extra.empty())) {
    lo = pieces.empty() ? extra[0].lo : pieces[0].lo;
    hi = pieces.empty() ? extra[0].hi : pieces[0].hi;
    for (const std::vector<PieceBounds>* list : {&pieces, &extra})
      for (const PieceBounds& pc : *list) {
        lo = {std::min(lo.x, pc.lo.x), std::min(lo.y, pc.lo.y)};
        hi = {std::max(hi.x, pc.hi.x), std::max(hi.y, pc.hi.y)};
      }
  }
  // Degenerate extents (all paths on one line) still get a cell size.
  const double span = std::max(hi.x - lo.x, hi.y - lo.y);
  const double pad = span > 0 ? span * 1e-9 : 1e-9;
  const Vec2d ext{std::max(hi.x - lo.x, span * 1e-3) + 2 * pad,
                  std::max(hi.y - lo.y, span * 1e-3) + 2 * pad};
  lo_ = {lo.x - pad, lo.y - pad};
  if (repeat) lo_ = {0, 0};
  const Vec2d size = repeat ? Vec2d{1, 1} : ext;
  if (resU <= 0 || resV <= 0) autoResolution(pieces, lo_, size, resU, resV);
  nu_ = resU;
  nv_ = resV;
  cell_ = {size.x / nu_, size.y / nv_};

  // Two passes (count, fill) into CSR storage.
  const size_t cells = size_t(nu_) * size_t(nv_);
  std::vector<uint32_t> start(cells + 1, 0);
  auto forCells = [&](const PieceBounds& pc, auto&& fn) {
    const Vec2d a = pc.lo, b = pc.hi;
    // clampedCell: pieces far outside a repeat tile must not overflow long.
    long i0 = clampedCell((a.x - lo_.x) / cell_.x), i1 = clampedCell((b.x - lo_.x) / cell_.x);
    long j0 = clampedCell((a.y - lo_.y) / cell_.y), j1 = clampedCell((b.y - lo_.y) / cell_.y);
    i0 = std::clamp(i0, 0L, long(nu_) - 1); i1 = std::clamp(i1, 0L, long(nu_) - 1);
    j0 = std::clamp(j0, 0L, long(nv_) - 1); j1 = std::clamp(j1, 0L, long(nv_) - 1);
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) fn(size_t(j) * size_t(nu_) + size_t(i));
  };
  for (const PieceBounds& pc : pieces) forCells(pc, [&](size_t c) { ++start[c + 1]; });
  for (size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<uint32_t> items(start[cells], 0);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const PieceBounds& pc : pieces) forCells(pc, [&](size_t c) { items[fill[c]++] = pc.id; });
  cellStart_.assign(start);
  items_.assign(items);
}

}  // namespace furrow
