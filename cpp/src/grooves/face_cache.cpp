// Paper 5.6: "cache projected sections between footprints where they
// repeat". The faces of the surface (5.2-5.3) around a footprint depend on
// the footprint only through the region they are clipped to and the faces
// culled for its view: the surface itself is the heightfield of the strips
// that reach it. Straight strips of constant scale are the same for every
// footprint, so the footprints that meet the same set of them (the pixels
// around one crossing or end) share one surface: its faces are built once
// over the strips' whole extent, for every view (nothing culled), relative
// to a point of the strips, and each footprint takes those that reach its
// region and can matter to it, moved to its centre. What an entry holds is
// a function of its key alone, so a footprint's result does not depend on
// which footprint filled the cache, on the thread count or the tile order.
// The ground depends on the region (it is what the strips leave of it) and
// is built per footprint, first, as buildFaces orders it.
#include <algorithm>
#include <cmath>

#include "grooves/footprint_kernel.h"
#include "grooves/intersections.h"

namespace furrow {
namespace {

using Entry = IntersectionScratch::CachedFaces;

bool sameKey(const Entry& e, const GrooveSurface& surf, const std::vector<Strip>& strips) {
  if (e.surface != &surf || e.strips.size() != strips.size()) return false;
  for (size_t i = 0; i < strips.size(); ++i) {
    const Strip &a = e.strips[i], &b = strips[i];
    if (a.piece != b.piece || a.shift.x != b.shift.x || a.shift.y != b.shift.y) return false;
  }
  return true;
}

// The entry for the footprint's strips: their faces over their extent.
void fill(const GrooveSurface& surf, Entry& e, IntersectionScratch& s, GrooveCounters& counters) {
  e.surface = &surf;
  // Relative to the first strip's first vertex in its tile, from the path
  // data alone (not from the footprint that asks first).
  const Strip& s0 = s.strips.front();
  e.origin = Vec2d(surf.pathVertices[s0.piece]) + s0.shift;
  e.strips.clear();
  Vec2d lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  double width = INFINITY;
  for (const Strip& f : s.strips) {
    Strip st;
    segmentStrip(surf, f.piece, f.shift, e.origin, st);  // succeeded for the footprint
    e.strips.push_back(st);
    const GrooveProfileData& pr = surf.profiles[size_t(st.profile)];
    const double b0 = st.scale * pr.bMin, b1 = st.scale * pr.bMax;
    width = std::min(width, b1 - b0);
    for (double l : {st.l0, st.l1})
      for (double b : {b0, b1}) {
        const Vec2d p = st.O + st.T * l + st.B * b;
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
      }
  }
  Section5Region whole;
  whole.lo = whole.seenLo = lo;
  whole.hi = whole.seenHi = hi;
  std::swap(s.strips, e.strips);
  // Slivers below 1e-12 of the narrowest groove's squared width are
  // rounding where faces meet (the footprint's own threshold is scaled by
  // its area, which the entry cannot know; polygonRatios drops what is
  // left of them against the footprint).
  buildFaces(surf, nullptr, whole, width * width, false, s, counters);
  std::swap(s.strips, e.strips);
  std::swap(s.faces, e.faces);
  e.boxes.resize(e.faces.size());
  for (size_t i = 0; i < e.faces.size(); ++i) {
    const Face& f = e.faces[i];
    IntersectionScratch::Box& b = e.boxes[i];
    b.lo = {INFINITY, INFINITY};
    b.hi = {-INFINITY, -INFINITY};
    for (int k = 0; k < f.n; ++k) {
      b.lo = {std::min(b.lo.x, f.v[k].x), std::min(b.lo.y, f.v[k].y)};
      b.hi = {std::max(b.hi.x, f.v[k].x), std::max(b.hi.y, f.v[k].y)};
    }
  }
  ++counters.faceCacheMisses;
}

}  // namespace

void footprintFaces(const GrooveSurface& surf, const GrooveQuery& q, const Section5Region& r,
                    double minArea, IntersectionScratch& s, GrooveCounters& counters) {
  const bool reusable = std::all_of(s.strips.begin(), s.strips.end(),
                                    [](const Strip& st) { return st.reusable; });
  if (!reusable || s.strips.empty()) {
    buildFaces(surf, &q, r, minArea, true, s, counters);
    return;
  }
  Entry* e = nullptr;
  for (Entry& c : s.cache)
    if (sameKey(c, surf, s.strips)) e = &c;
  if (e) {
    ++counters.faceCacheHits;
  } else {
    e = &s.cache[0];  // the least recently used
    for (Entry& c : s.cache)
      if (c.used < e->used) e = &c;
    fill(surf, *e, s, counters);
  }
  e->used = ++s.cacheClock;
  s.faces.clear();
  groundFaces(surf, r, minArea, s, counters);
  // The entry's faces that reach the region and can be seen or shadow,
  // relative to the footprint centre.
  const Vec2d D = e->origin - q.F;
  const Vec2d lo = r.lo - D, hi = r.hi - D;  // the region in the entry's coordinates
  for (size_t i = 0; i < e->faces.size(); ++i) {
    const IntersectionScratch::Box& b = e->boxes[i];
    if (b.hi.x < lo.x || b.lo.x > hi.x || b.hi.y < lo.y || b.lo.y > hi.y) continue;
    const Face& f = e->faces[i];
    if (!r.needs(q, f.normal, b.lo + D, b.hi + D)) continue;
    s.faces.push_back(f);
    Face& g = s.faces.back();
    for (int k = 0; k < g.n; ++k) g.v[k] = {g.v[k].x + D.x, g.v[k].y + D.y, g.v[k].z};
    g.c = dot(g.normal, g.v[0]);
  }
}

}  // namespace furrow
