// The unified cross-section of a footprint (paper 4.2, figure 5b): placed
// groove profiles merged into one polyline over b, with ground facets
// between and around them.
//
// Heightfield rule (the product's surface definition, shared with the
// geometry method): each placed groove g defines h_g(b) on its b-range
// [first b, last b], piecewise linear through its points (at a vertical wall
// the left and right limits differ). Then
//   H(b) = min { h_g(b) : g contains b, h_g(b) < 0 }   if that set is not empty,
//        = max { h_g(b) : g contains b }               otherwise (all >= 0: peaks),
//        = 0 (ground)                                  outside every groove.
//
// Algorithm.
// 1. Order the profiles by first b (scratch.order; sorted only if needed) and
//    group them into clusters whose b-ranges overlap or touch (first b <= the
//    running max of last b + the placement's rounding, `junction`): grooves
//    laid edge to edge meet without a ridge between them whichever way the
//    rounding of their placement falls (a gap of a few ulps would otherwise
//    leave a knife-edge ridge of full wall height that masks and casts a
//    shadow, an overlap none); the geometry method welds them likewise.
// 2. A cluster of one profile (the common case) is copied as it is, with a
//    ground facet from the previous end: no envelope work.
// 3. An overlap cluster is swept over its distinct vertex b's v_0 < v_1 < ...
//    (scratch.breaks). On an open vertex interval (v_k, v_k+1) every groove
//    either covers it entirely or not at all (an interval no groove covers
//    is a junction gap below the rounding: skipped, the facets on either
//    side meet across it), and each covering groove is one
//    linear facet there (scratch.lines, heights y0, y1 at the two ends). H is
//    then linear between the interval's breakpoints: the zero crossings of
//    the lines and their pairwise crossings (scratch.sub, as fractions s of
//    the interval). On each sub-interval the facet realising H is the one the
//    rule picks at the sub-interval's midpoint (robust: no tie decisions at
//    the breakpoints themselves), and H there is that facet's line.
// 4. Consecutive pieces from the same source facet are merged (they are on the
//    same line). Where H jumps (vertical walls of a profile, a groove
//    cutting a peak of another at its zero crossing, a profile end that is
//    not at w = 0) two points with equal b are emitted; the vertical facet
//    between takes the source of a profile's vertical facet at that b that
//    overlaps the jump the most, else the source of the higher side (the
//    wall is the side of the material that was cut).
// Degenerate facets (repeated points) are dropped. Output b is non-decreasing.
// Source of a facet: (groove, facet index in the ORIGINAL profile), i.e.
// placed facet k of a mirrored profile is facet count - 2 - k; (-1, -1) for
// ground.
#include <algorithm>
#include <cmath>
#include <limits>

#include "grooves/section_kernel.h"

namespace furrow {

namespace {

using Line = UnifiedSection::Scratch::Line;

constexpr FacetSource kGround{-1, -1};
constexpr double kEps = std::numeric_limits<double>::epsilon();

inline bool sameSource(const FacetSource& a, const FacetSource& b) {
  return a.groove == b.groove && a.facet == b.facet;
}

inline FacetSource sourceOf(const PlacedProfile& pr, int k) {
  return {pr.groove, pr.mirrored ? pr.count - 2 - k : k};
}

inline bool validProfile(const PlacedProfile& pr) {
  if (pr.count < 2 || pr.points == nullptr) return false;
  for (int i = 0; i < pr.count; ++i)
    if (!std::isfinite(pr.points[i].x) || !std::isfinite(pr.points[i].y)) return false;
  return pr.points[0].x <= pr.points[pr.count - 1].x;
}

inline double firstB(const PlacedProfile& pr) { return pr.points[0].x; }
inline double lastB(const PlacedProfile& pr) { return pr.points[pr.count - 1].x; }

// Appends points to the output; the facet ending at each new point gets a
// source. Repeated points are dropped, b is kept non-decreasing.
struct Emitter {
  UnifiedSection& out;
  Vec2d last;  // kept in a register: re-reading points.back() after each
               // push_back would chain every emit through memory
  explicit Emitter(UnifiedSection& o) : out(o), last(o.points.back()) {}
  void to(double b, double w, FacetSource src) {
    if (b < last.x) b = last.x;
    if (b == last.x && w == last.y) return;
    last = {b, w};
    out.points.push_back(last);
    out.sources.push_back(src);
  }
};

// Placed facet j of pr covering the open interval just right of v (pr must
// contain it): points[j].b <= v < points[j+1].b.
inline int segmentRightOf(const PlacedProfile& pr, double v) {
  const Vec2d* p = pr.points;
  const Vec2d* ub = std::upper_bound(p, p + pr.count, v,
                                     [](double x, const Vec2d& q) { return x < q.x; });
  int j = int(ub - p) - 1;
  if (j < 0) j = 0;
  if (j > pr.count - 2) j = pr.count - 2;
  return j;
}

// h on placed facet j at v, exact at the facet's end points.
inline double heightOn(const PlacedProfile& pr, int j, double v) {
  const Vec2d a = pr.points[j], b = pr.points[j + 1];
  if (v <= a.x) return a.y;
  if (v >= b.x) return b.y;
  return a.y + (b.y - a.y) * ((v - a.x) / (b.x - a.x));
}

// Source of the vertical facet of a jump at b = v between heights yl and yr.
FacetSource jumpSource(const PlacedProfile* profiles, const int32_t* order, int k0, int k1,
                       bool atVertex, double v, double yl, double yr, FacetSource srcL,
                       FacetSource srcR) {
  const double lo = std::min(yl, yr), hi = std::max(yl, yr);
  if (atVertex) {
    double best = 0.0;
    FacetSource bestSrc{};
    bool found = false;
    for (int k = k0; k < k1; ++k) {
      const PlacedProfile& pr = profiles[order[k]];
      const Vec2d* p = pr.points;
      if (v < p[0].x || v > p[pr.count - 1].x) continue;
      const Vec2d* lb = std::lower_bound(p, p + pr.count, v,
                                         [](const Vec2d& q, double x) { return q.x < x; });
      for (int j = int(lb - p); j + 1 < pr.count && p[j + 1].x == v; ++j) {
        if (p[j].x != v) continue;
        const double a = std::min(p[j].y, p[j + 1].y), b = std::max(p[j].y, p[j + 1].y);
        const double ov = std::min(b, hi) - std::max(a, lo);
        if (ov > best) {  // the wall facet that overlaps the jump the most
          best = ov;
          bestSrc = sourceOf(pr, j);
          found = true;
        }
      }
    }
    if (found) return bestSrc;
  }
  if (srcL.groove < 0) return srcR;
  if (srcR.groove < 0) return srcL;
  return yl > yr ? srcL : srcR;
}

// The envelope of one overlap cluster order[k0..k1).
void emitCluster(const PlacedProfile* profiles, int k0, int k1, UnifiedSection& out) {
  auto& sc = out.scratch;
  const int32_t* order = sc.order.data();
  sc.breaks.clear();
  for (int k = k0; k < k1; ++k) {
    const PlacedProfile& pr = profiles[order[k]];
    for (int i = 0; i < pr.count; ++i) sc.breaks.push_back(pr.points[i].x);
  }
  std::sort(sc.breaks.begin(), sc.breaks.end());
  sc.breaks.erase(std::unique(sc.breaks.begin(), sc.breaks.end()), sc.breaks.end());
  const double* v = sc.breaks.data();
  const int nv = int(sc.breaks.size());

  Emitter em(out);
  em.to(v[0], 0.0, kGround);
  // Pending piece: the facet being extended ends at (pendB, pendW).
  bool pending = false;
  double pendB = v[0], pendW = 0.0, pendScale = 0.0;
  FacetSource pendSrc = kGround;
  int pendProfile = -1;  // profiles[] index of the pending piece (-1 = ground)

  // Starts a new piece at (b, y) from source src (with height scale `scale`
  // for the continuity tolerance). atVertex: b is a vertex of the cluster.
  auto startPiece = [&](double b, double y, FacetSource src, int profile, double scale,
                        bool atVertex) {
    // Same facet of the same placed profile: the same line, merge.
    if (pending && profile == pendProfile && sameSource(pendSrc, src)) return;
    const double yPrev = pending ? pendW : 0.0;
    const double tol = 16.0 * kEps * (scale + pendScale);
    if (pending) em.to(b, yPrev, pendSrc);
    if (std::fabs(y - yPrev) > tol) {
      const FacetSource prevSrc = pending ? pendSrc : kGround;
      em.to(b, y, jumpSource(profiles, order, k0, k1, atVertex, b, yPrev, y, prevSrc, src));
    }
    pendSrc = src;
    pendProfile = profile;
    pending = true;
  };

  for (int iv = 0; iv + 1 < nv; ++iv) {
    const double va = v[iv], vb = v[iv + 1], len = vb - va;
    // Facets covering (va, vb).
    sc.lines.clear();
    for (int k = k0; k < k1; ++k) {
      const PlacedProfile& pr = profiles[order[k]];
      if (firstB(pr) > va || lastB(pr) < vb) continue;
      const int j = segmentRightOf(pr, va);
      Line l;
      l.y0 = heightOn(pr, j, va);
      l.y1 = heightOn(pr, j, vb);
      const FacetSource s = sourceOf(pr, j);
      l.groove = s.groove;
      l.facet = s.facet;
      l.profile = order[k];
      sc.lines.push_back(l);
    }
    const int nl = int(sc.lines.size());
    const Line* L = sc.lines.data();
    if (nl == 0) continue;  // a junction gap: the pending facet reaches across
    // Breakpoints of H inside the interval, as fractions s in (0, 1).
    sc.sub.clear();
    for (int a = 0; a < nl; ++a) {
      const double y0 = L[a].y0, y1 = L[a].y1;
      if ((y0 < 0 && y1 > 0) || (y0 > 0 && y1 < 0)) {
        const double s = y0 / (y0 - y1);
        if (s > 0 && s < 1) sc.sub.push_back(s);
      }
      for (int c = a + 1; c < nl; ++c) {
        const double d0 = y0 - L[c].y0, d1 = y1 - L[c].y1;
        if ((d0 < 0 && d1 > 0) || (d0 > 0 && d1 < 0)) {
          const double s = d0 / (d0 - d1);
          if (s > 0 && s < 1) sc.sub.push_back(s);
        }
      }
    }
    std::sort(sc.sub.begin(), sc.sub.end());
    sc.sub.push_back(1.0);
    double sa = 0.0;
    for (double sb : sc.sub) {
      if (!(sb > sa)) continue;
      const double mid = 0.5 * (sa + sb);
      // The rule at the midpoint: min of the negative heights, else max.
      int neg = -1, pos = -1;
      double yNeg = 0.0, yPos = 0.0;
      for (int a = 0; a < nl; ++a) {
        const double y = L[a].y0 + mid * (L[a].y1 - L[a].y0);
        if (y < 0) {
          if (neg < 0 || y < yNeg) neg = a, yNeg = y;
        } else if (pos < 0 || y > yPos) {
          pos = a, yPos = y;
        }
      }
      const Line& g = L[neg >= 0 ? neg : pos];
      auto at = [&](double s) {
        return s <= 0.0 ? g.y0 : (s >= 1.0 ? g.y1 : g.y0 + s * (g.y1 - g.y0));
      };
      const double ba = sa <= 0.0 ? va : va + sa * len;
      const double bb = sb >= 1.0 ? vb : va + sb * len;
      const double lineScale = std::max(std::fabs(g.y0), std::fabs(g.y1));
      startPiece(ba, at(sa), FacetSource{g.groove, g.facet}, g.profile, lineScale, sa <= 0.0);
      pendB = bb;
      pendW = at(sb);
      pendScale = lineScale;
      sa = sb;
    }
  }
  // Close the cluster back to the ground.
  if (pending) {
    em.to(pendB, pendW, pendSrc);
    if (pendW != 0.0)
      em.to(pendB, 0.0,
            jumpSource(profiles, order, k0, k1, true, pendB, pendW, 0.0, pendSrc, kGround));
  }
}

// A profile that overlaps no other: copied as it is.
void emitSingle(const PlacedProfile& pr, UnifiedSection& out) {
  Emitter em(out);
  const Vec2d* p = pr.points;
  const int n = pr.count;
  em.to(p[0].x, 0.0, kGround);
  em.to(p[0].x, p[0].y, sourceOf(pr, 0));  // dropped when the profile starts at w = 0
  for (int j = 1; j < n; ++j) {
    // A run of points at one b is ONE wall, from the height before the run
    // to the height after it, as in emitCluster and the geometry method: the
    // heights in between (a zero-width fin) are not part of the heightfield,
    // so a fin must not depend on whether rounding clusters the profile with
    // a neighbour (docs/numerics.md). The wall takes the run's facet that
    // overlaps the jump the most.
    if (j + 1 < n && p[j + 1].x == p[j].x && p[j - 1].x == p[j].x) continue;
    int src = j - 1;
    if (p[j - 1].x == p[j].x && j >= 2 && p[j - 2].x == p[j].x) {
      int first = j - 1;
      while (first > 0 && p[first - 1].x == p[j].x) --first;
      const double y0 = p[first].y;
      const double lo = std::min(y0, p[j].y), hi = std::max(y0, p[j].y);
      double best = -1.0;
      for (int k = first; k < j; ++k) {
        const double ov = std::min(hi, std::max(p[k].y, p[k + 1].y)) -
                          std::max(lo, std::min(p[k].y, p[k + 1].y));
        if (ov > best) best = ov, src = k;
      }
    }
    em.to(p[j].x, p[j].y, sourceOf(pr, src));
  }
  em.to(p[n - 1].x, 0.0, sourceOf(pr, n - 2));
}

}  // namespace

void unifySection(const PlacedProfile* profiles, int count, double bMin, double bMax,
                  UnifiedSection& out) {
  out.clear();
  auto& sc = out.scratch;
  sc.order.clear();
  bool sorted = true;
  double lo = std::isfinite(bMin) ? bMin : HUGE_VAL;
  double hi = std::isfinite(bMax) ? bMax : -HUGE_VAL;
  for (int i = 0; i < count; ++i) {
    const PlacedProfile& pr = profiles[i];
    if (!validProfile(pr)) continue;
    if (!sc.order.empty() && firstB(pr) < firstB(profiles[sc.order.back()])) sorted = false;
    sc.order.push_back(i);
    lo = std::min(lo, firstB(pr));
    hi = std::max(hi, lastB(pr));
  }
  if (!std::isfinite(lo)) lo = std::isfinite(hi) ? hi : 0.0;
  if (!std::isfinite(hi)) hi = lo;
  if (hi < lo) hi = lo;
  if (!sorted)
    std::sort(sc.order.begin(), sc.order.end(), [profiles](int32_t a, int32_t b) {
      const double fa = firstB(profiles[a]), fb = firstB(profiles[b]);
      return fa < fb || (fa == fb && a < b);
    });

  out.points.push_back({lo, 0.0});
  // Placement c + scale * b rounds to ~eps of the section's extent.
  const double junction = 16 * kEps * std::max(std::fabs(lo), std::fabs(hi));
  const int n = int(sc.order.size());
  for (int k = 0; k < n;) {
    double end = lastB(profiles[sc.order[k]]);
    int e = k + 1;
    while (e < n && firstB(profiles[sc.order[e]]) <= end + junction) {
      end = std::max(end, lastB(profiles[sc.order[e]]));
      ++e;
    }
    if (e == k + 1)
      emitSingle(profiles[sc.order[k]], out);
    else
      emitCluster(profiles, k, e, out);
    k = e;
  }
  Emitter{out}.to(hi, 0.0, kGround);
  if (out.points.size() < 2) {  // empty range: one zero-length ground facet
    out.points.push_back({lo, 0.0});
    out.sources.push_back(kGround);
  }
}

}  // namespace furrow
