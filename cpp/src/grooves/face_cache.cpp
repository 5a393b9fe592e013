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
// The ground is the entry's (its extent minus the strips) and, where the
// region reaches beyond that extent, plain ground rectangles: no strip is
// there.
#include <algorithm>
#include <cmath>

#include "grooves/footprint_kernel.h"
#include "grooves/intersections.h"
#include "grooves/uv_domain.h"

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
  whole.lo = whole.seenLo = e.lo = lo;
  whole.hi = whole.seenHi = e.hi = hi;
  std::swap(s.strips, e.strips);
  // Slivers below 1e-12 of the narrowest groove's squared width are
  // rounding where faces meet (the footprint's own threshold is scaled by
  // its area, which the entry cannot know; polygonRatios drops what is
  // left of them against the footprint).
  buildFaces(surf, nullptr, whole, width * width, s, counters);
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

// A ground face over the rectangle [lo, hi] (relative to the footprint).
void plainGround(const GrooveSurface& surf, const Vec2d& lo, const Vec2d& hi,
                 std::vector<Face>& faces) {
  if (!(hi.x > lo.x && hi.y > lo.y)) return;
  Face f;
  f.v[0] = {lo.x, lo.y, 0};
  f.v[1] = {hi.x, lo.y, 0};
  f.v[2] = {hi.x, hi.y, 0};
  f.v[3] = {lo.x, hi.y, 0};
  f.n = 4;
  f.normal = {0, 0, 1};
  f.c = 0;
  f.material = surf.surfaceMaterial;
  f.key = -1;
  f.ground = true;
  faces.push_back(f);
}

}  // namespace

void footprintFaces(const GrooveSurface& surf, const GrooveQuery& q, const Section5Region& r,
                    double minArea, IntersectionScratch& s, GrooveCounters& counters) {
  const bool reusable = std::all_of(s.strips.begin(), s.strips.end(),
                                    [](const Strip& st) { return st.reusable; });
  if (!reusable || s.strips.empty()) {
    buildFaces(surf, &q, r, minArea, s, counters);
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
  const Vec2d D = e->origin - q.F;
  // The region beyond the strips' extent [elo, ehi]: up to four rectangles.
  const Vec2d elo{std::max(e->lo.x + D.x, r.lo.x), std::max(e->lo.y + D.y, r.lo.y)};
  const Vec2d ehi{std::min(e->hi.x + D.x, r.hi.x), std::min(e->hi.y + D.y, r.hi.y)};
  if (!(ehi.x > elo.x && ehi.y > elo.y)) {
    plainGround(surf, r.lo, r.hi, s.faces);
  } else {
    plainGround(surf, r.lo, {elo.x, r.hi.y}, s.faces);
    plainGround(surf, {ehi.x, r.lo.y}, r.hi, s.faces);
    plainGround(surf, {elo.x, r.lo.y}, {ehi.x, elo.y}, s.faces);
    plainGround(surf, {elo.x, ehi.y}, {ehi.x, r.hi.y}, s.faces);
  }
  // The entry's faces that reach the region and can be seen or shadow,
  // relative to the footprint centre and cut to the region, as buildFaces
  // would have built them (a long face across the region would make the
  // occlusion tests of 5.4 take every other face as lying across its plane).
  const Vec2d lo = r.lo - D, hi = r.hi - D;  // the region in the entry's coordinates
  for (size_t i = 0; i < e->faces.size(); ++i) {
    const IntersectionScratch::Box& b = e->boxes[i];
    if (b.hi.x < lo.x || b.lo.x > hi.x || b.hi.y < lo.y || b.lo.y > hi.y) continue;
    const Face& f = e->faces[i];
    if (!r.needs(q, f.normal, b.lo + D, b.hi + D)) continue;
    // Left uninitialised (only [0, n) is read), as Face's storage: zeroing
    // 2 x 24 vertices per face cost as much as the cuts.
    union Buffer {
      Vec3d v[ConvexPolygon::kMaxVertices];
      Buffer() {}
    } bufA, bufB;
    Vec3d *v = bufA.v, *w = bufB.v;
    int n = f.n;
    for (int k = 0; k < n; ++k) v[k] = {f.v[k].x + D.x, f.v[k].y + D.y, f.v[k].z};
    // sign * (coordinate `axis` - bound) <= 0, a vertical half-space.
    auto side = [&](int axis, double bound, double sign) {
      if (n < 3) return;
      const HalfPlane h{axis == 0 ? sign : 0.0, axis == 0 ? 0.0 : sign, -sign * bound};
      n = cutVertical(v, n, w, h);
      std::swap(v, w);
    };
    if (b.lo.x < lo.x) side(0, r.lo.x, -1);
    if (b.hi.x > hi.x) side(0, r.hi.x, +1);
    if (b.lo.y < lo.y) side(1, r.lo.y, -1);
    if (b.hi.y > hi.y) side(1, r.hi.y, +1);
    if (n < 3) continue;
    s.faces.emplace_back();
    Face& g = s.faces.back();
    std::copy(v, v + n, g.v);
    g.n = n;
    g.normal = f.normal;
    g.c = dot(g.normal, g.v[0]);
    g.material = f.material;
    g.key = f.key;
    g.ground = f.ground;
  }
}

}  // namespace furrow
