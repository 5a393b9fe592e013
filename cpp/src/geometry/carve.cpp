// Phase 1: carve every strip's groove into the cell complex (docs/geometry.md).
//
// For each strip, the cells near it (a bucket grid, then the boundary
// half-planes) are split by the strip boundary (the end lines and the two
// outer breaklines); the part inside is split by the inner breaklines
// b = s b_k, and each resulting cell records (strip, facet k). Splits are
// restricted to cells that meet the strip, so distant grooves do not cut
// each other's cells. Afterwards every cell lies inside one facet region or
// outside the strip of every groove: over a cell each groove that covers it
// is one plane (strip.h), which is what the heightfield rule needs.
#include <algorithm>
#include <cmath>

#include "geometry/phases.h"

namespace furrow::geometry {
namespace {

// Buckets of the carving grid span this many typical strip widths: a strip
// visits a few rows of them, a cell between two grooves one row.
constexpr double kBucketWidths = 2.0;

// Facet k, or the nearest non-vertical facet before it (a cell can only land
// on a vertical facet's zero-width region through rounding).
int solid(const Strip& s, int k) {
  while (s.isVertical[size_t(k)] && k > 0) --k;
  while (s.isVertical[size_t(k)]) ++k;
  return k;
}

void carveStrip(CellComplex& cx, const std::vector<Strip>& strips, int32_t index,
                std::vector<int32_t>& near) {
  const Strip& s = strips[size_t(index)];
  cx.near(s.polygon.data(), int(s.polygon.size()), near);
  const int last = s.profileCount - 2;  // facets 0 .. last
  for (int32_t c : near) {
    if (!cx.alive(c)) continue;
    bool out = false;
    for (const Line& h : s.boundary) out = out || cx.outside(c, h);
    if (out) continue;
    int32_t cur = c;
    for (const Line& h : s.boundary) {  // keep the inside (negative) part
      cur = cx.split(cur, h).first;
      if (cur < 0) break;
    }
    if (cur < 0) continue;
    for (int k = 1; k <= last; ++k) {
      const auto [below, above] = cx.split(cur, s.breaklines[size_t(k)]);  // below: facet k-1
      if (below >= 0) cx.addMember(below, {index, solid(s, k - 1)});
      cur = above;
      if (cur < 0) break;
    }
    if (cur >= 0) cx.addMember(cur, {index, solid(s, last)});
  }
}

}  // namespace

void carve(CellComplex& cx, const std::vector<Strip>& strips, PeakMeter& meter) {
  double cellSize = 0;  // no grid for a few strips
  Vec2d lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  if (strips.size() > 32) {  // bucket the cells by the typical strip width
    std::vector<double> sizes;
    sizes.reserve(strips.size());
    for (const Strip& s : strips) {
      Vec2d a = s.polygon[0], b = s.polygon[0];
      for (const Vec2d& p : s.polygon) {
        a = {std::min(a.x, p.x), std::min(a.y, p.y)};
        b = {std::max(b.x, p.x), std::max(b.y, p.y)};
      }
      lo = {std::min(lo.x, a.x), std::min(lo.y, a.y)};
      hi = {std::max(hi.x, b.x), std::max(hi.y, b.y)};
      sizes.push_back(s.bHi - s.bLo);
    }
    std::sort(sizes.begin(), sizes.end());
    const size_t n = sizes.size();
    const double median = n % 2 ? sizes[n / 2] : 0.5 * (sizes[n / 2 - 1] + sizes[n / 2]);
    const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
    // at most ~4 sqrt(strips) buckets a side: a few long strips (figure 14)
    // would otherwise pay for rows that no cell needs
    const double most = std::min(512.0, std::ceil(4.0 * std::sqrt(double(strips.size()))));
    cellSize = std::max({kBucketWidths * median, extent / most, 1e-12});
  }
  cx.beginQueries(lo, hi, cellSize);
  std::vector<int32_t> near;
  for (int32_t i = 0; i < int32_t(strips.size()); ++i) carveStrip(cx, strips, i, near);
  meter.note(near.capacity() * sizeof(int32_t));  // the index and the cells at their largest
  cx.endQueries();
  cx.compact(meter);
}

}  // namespace furrow::geometry
