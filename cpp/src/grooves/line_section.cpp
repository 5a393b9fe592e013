// The heightfield of docs/grooves.md along one line of the UV plane: each
// strip's restriction to the line is a placed profile (stretched where the
// line crosses the strip obliquely, a box where it runs along it, cut by the
// strip's straight ends), and unifySection combines them by the heightfield
// rule exactly as for parallel grooves (4.2). Walls (5.3) are the difference
// of the sections on the two sides of a line where the surface jumps.
#include <algorithm>
#include <cmath>

#include "grooves/intersections.h"
#include "grooves/section_kernel.h"

namespace furrow {
namespace {

// Relative tolerance for "on the line": coordinates are relative to the
// footprint centre, so this is scale-free.
constexpr double kOnLine = 1e-12;

// Is v (moving by dv off the line, on the evaluated side) inside [lo, hi]?
bool insideSided(double v, double dv, double lo, double hi, double tol) {
  if (v > lo + tol && v < hi - tol) return true;
  if (std::abs(v - lo) <= tol) return dv > 0 && hi > lo + tol;
  if (std::abs(v - hi) <= tol) return dv < 0 && hi > lo + tol;
  return false;
}

// Height of a scaled profile at b, approached from the right (fromRight) or
// the left where b sits on a vertical wall; and the facet holding b. A b
// within tol of a breakpoint is that breakpoint: the line of a profile wall
// is found again from rounded coordinates.
double profileAt(const Vec2d* p, int count, double scale, double b, bool fromRight, double tol,
                 int& facet) {
  facet = -1;
  for (int k = 0; k < count; ++k)
    if (std::abs(b - scale * p[k].x) <= tol) b = scale * p[k].x;
  for (int k = 0; k + 1 < count; ++k) {
    const double b0 = scale * p[k].x, b1 = scale * p[k + 1].x;
    const bool in = fromRight ? (b >= b0 && b < b1) : (b > b0 && b <= b1);
    if (!in) continue;
    facet = k;
    const double t = (b - b0) / (b1 - b0);
    return scale * (p[k].y + (p[k + 1].y - p[k].y) * t);
  }
  return 0.0;
}

}  // namespace

void lineSection(const GrooveSurface& surf, const Strip* strips, int count, const Vec2d& a,
                 const Vec2d& m, int side, double s0, double s1, IntersectionScratch& s,
                 UnifiedSection& out) {
  const Vec2d nrm = Vec2d{-m.y, m.x} * double(side);
  s.placedPoints.clear();
  s.placedFacet.clear();
  s.placedStrip.clear();
  // Offsets first: placedPoints may reallocate while it grows.
  auto& spans = s.placedSpans;
  spans.clear();
  auto push = [&](double x, double w, int32_t facet) {
    s.placedPoints.push_back({x, w});
    s.placedFacet.push_back(facet);
  };
  for (int j = 0; j < count; ++j) {
    const Strip& st = strips[j];
    const GrooveProfileData& pr = surf.profiles[size_t(st.profile)];
    const Vec2d* pts = &surf.profilePoints[size_t(pr.firstPoint)];
    const int np = pr.pointCount;
    const double tol = kOnLine * std::max(st.scale * (pr.bMax - pr.bMin), 1e-300);
    const Vec2d rel = a - st.O;
    const double ba = dot(st.B, rel), bm = dot(st.B, m), db = dot(st.B, nrm);
    const double la = dot(st.T, rel), tm = dot(st.T, m), dl = dot(st.T, nrm);
    // The part of the line inside the strip's length [l0, l1].
    double c0 = s0, c1 = s1;
    if (std::abs(tm) > kOnLine) {
      double e0 = (st.l0 - la) / tm, e1 = (st.l1 - la) / tm;
      if (e0 > e1) std::swap(e0, e1);
      c0 = std::max(c0, e0);
      c1 = std::min(c1, e1);
    } else if (!insideSided(la, dl, st.l0, st.l1, tol)) {
      continue;
    }
    const size_t first = s.placedPoints.size();
    if (std::abs(bm) > kOnLine) {
      // Oblique: profile point k lies at s_k = (b_k - ba) / bm (reversed
      // when bm < 0), clipped to [c0, c1] with drops to the ground there.
      double e0 = (st.scale * pr.bMin - ba) / bm, e1 = (st.scale * pr.bMax - ba) / bm;
      if (e0 > e1) std::swap(e0, e1);
      c0 = std::max(c0, e0);
      c1 = std::min(c1, e1);
      if (!(c1 > c0)) continue;
      const bool rev = bm < 0;
      auto S = [&](int k) { return (st.scale * pts[rev ? np - 1 - k : k].x - ba) / bm; };
      auto W = [&](int k) { return st.scale * pts[rev ? np - 1 - k : k].y; };
      auto facetOf = [&](int k) { return int32_t(rev ? np - 2 - k : k); };  // segment k..k+1
      const double tolS = tol / std::abs(bm);
      auto at = [&](double x, bool fromRight, int32_t& f) {
        for (int k = 0; k < np; ++k)
          if (std::abs(x - S(k)) <= tolS) x = S(k);
        for (int k = 0; k + 1 < np; ++k) {
          const double x0 = S(k), x1 = S(k + 1);
          if (fromRight ? (x >= x0 && x < x1) : (x > x0 && x <= x1)) {
            f = facetOf(k);
            return W(k) + (W(k + 1) - W(k)) * ((x - x0) / (x1 - x0));
          }
        }
        f = -1;
        return 0.0;
      };
      int32_t f0, f1;
      const double w0 = at(c0, true, f0), w1 = at(c1, false, f1);
      if (w0 != 0) push(c0, 0, -1);
      push(c0, w0, f0);
      for (int k = 0; k < np; ++k) {
        const double x = S(k);
        if (x > c0 && x < c1) push(x, W(k), k + 1 < np ? facetOf(k) : -1);
      }
      push(c1, w1, -1);
      if (w1 != 0) push(c1, 0, -1);
    } else {
      // Along the strip: a constant height over the strip's length.
      if (!(c1 > c0)) continue;
      if (!insideSided(ba, db, st.scale * pr.bMin, st.scale * pr.bMax, tol)) continue;
      int32_t f;
      const double h = profileAt(pts, np, st.scale, ba, db >= 0, tol, f);
      if (h == 0) continue;
      push(c0, 0, -1);
      push(c0, h, f);
      push(c1, h, -1);
      push(c1, 0, -1);
    }
    spans.push_back({first, s.placedPoints.size() - first});
    s.placedStrip.push_back(j);
  }
  s.placed.resize(spans.size());
  for (size_t i = 0; i < spans.size(); ++i) {
    PlacedProfile& pp = s.placed[i];
    pp.points = s.placedPoints.data() + spans[i].first;
    pp.count = int(spans[i].n);
    pp.groove = int32_t(i);
    pp.mirrored = false;
  }
  unifySection(s.placed.data(), int(s.placed.size()), s0, s1, out);
  // Name (strip, original facet) instead of (placed profile, placed facet).
  for (FacetSource& src : out.sources) {
    if (src.groove < 0) continue;
    const size_t g = size_t(src.groove);
    const int32_t f = s.placedFacet[spans[g].first + size_t(src.facet)];
    src = f < 0 ? FacetSource{} : FacetSource{s.placedStrip[g], f};
  }
}

}  // namespace furrow
