// Paper 5.2-5.3: the faces of the grooved surface around a section-5
// footprint. Each strip facet starts as its convex region in UV (the
// footprint region clipped by the facet's two breaklines and the strip's
// ends); the heightfield rule then removes what other grooves cut away or
// cover: the paper's "projected cross-sections of the intersecting grooves"
// subtracted from the facet, here as the exact convex regions where another
// facet wins (a deeper penetrating facet, any penetration over a protrusion,
// a higher protrusion). Ends need no special case: a straight end is the
// strip's end line, so an intersected end extends the ending groove's
// section into the other groove and an isolated end closes with the
// groove's own cross-section as its end wall (the paper's perpendicular half
// groove); corners, T-junctions of different depths and protrusions crossing
// penetrations follow from the same rule. Vertical walls stand where the
// surface jumps: between the sections of the two sides of each profile
// wall, end line and (with protrusions) zero line, from lineSection.
#include <algorithm>
#include <cmath>

#include "grooves/intersections.h"

namespace furrow {
namespace {

using Candidate = IntersectionScratch::Candidate;

// The half-plane of UV points where l <= x . d + c (a strip bound).
HalfPlane bound(const Vec2d& d, double c) { return {d.x, d.y, -c}; }

ConvexPolygon stripFacetRegion(const ConvexPolygon& region, const Strip& st, double bA, double bB) {
  const double bo = dot(st.B, st.O), lo = dot(st.T, st.O);
  ConvexPolygon r = clip(region, bound(st.B * -1.0, -(bo + bA)));  // b >= bA
  r = clip(r, bound(st.B, bo + bB));                               // b <= bB
  if (std::isfinite(st.l0)) r = clip(r, bound(st.T * -1.0, -(lo + st.l0)));
  if (std::isfinite(st.l1)) r = clip(r, bound(st.T, lo + st.l1));
  return r;
}

double heightAt(const Candidate& c, const Vec2d& p) { return c.ax * p.x + c.ay * p.y + c.az; }

// Does candidate j win over f (the heightfield rule, docs/grooves.md) on
// part of f's region? Writes that part's half-plane (eval <= 0 inside) or
// sets `all` when j wins wherever both exist; lo, hi: the bounds of f's
// region.
bool beats(const Candidate& j, int ji, const Candidate& f, int fi, const Vec2d& lo,
           const Vec2d& hi, double tolZ, HalfPlane& h, bool& all) {
  all = false;
  if (f.cls < 0 && j.cls >= 0) return false;  // only a deeper cut wins over a cut
  if (f.cls >= 0 && j.cls < 0) { all = true; return true; }  // a cut removes any relief
  // Both cuts: j wins where z_j < z_f. Both reliefs: where z_j > z_f.
  const double sgn = f.cls < 0 ? 1.0 : -1.0;
  h = {sgn * (j.ax - f.ax), sgn * (j.ay - f.ay), sgn * (j.az - f.az)};
  const double span = std::abs(h.a) * (hi.x - lo.x) + std::abs(h.b) * (hi.y - lo.y);
  if (span > tolZ) return true;
  // The same plane over f (coplanar facets, or ground-level facets): a
  // tie, decided once so that the shared area is counted exactly once. The
  // ground loses to every groove facet, else the lower index wins.
  const double mid = h.eval(f.region.centroid());
  if (mid < -tolZ) { all = true; return true; }
  if (mid > tolZ) return false;
  const bool jWins = f.strip < 0 || (j.strip >= 0 && ji < fi);
  all = jWins;
  return jWins;
}

// The runs of one strip's candidates that form one convex cut (slopes
// non-decreasing in b) or one concave relief (non-increasing): consecutive
// profile facets, with no wall (a jump) between them. Over such a run the height is the maximum (cut) or minimum (relief)
// of its facets' planes, so where it is deeper (higher) than a facet's
// plane it is so for every one of its planes: the parts where the run's
// candidates win over a facet are one convex region, the run's band cut by
// each candidate's half-plane (a candidate that cannot win there rules out
// the whole run: the others' planes lie beyond its own).
void buildChains(const ConvexPolygon& region, IntersectionScratch& s) {
  s.chains.clear();
  const int nc = int(s.candidates.size());
  for (int i = 1; i < nc;) {  // candidate 0 is the ground
    const Candidate& a = s.candidates[size_t(i)];
    int e = i + 1;
    while (a.cls != 0 && e < nc) {
      const Candidate& p = s.candidates[size_t(e - 1)];
      const Candidate& c = s.candidates[size_t(e)];
      const bool curving = a.cls < 0 ? c.slope >= p.slope : c.slope <= p.slope;
      if (c.strip != a.strip || c.cls != a.cls || c.facet != p.facet + 1 || c.b0 != p.b1 ||
          !curving)
        break;
      ++e;
    }
    IntersectionScratch::Chain ch;
    ch.first = i;
    ch.end = e;
    ch.region = e == i + 1 ? a.region
                           : stripFacetRegion(region, s.strips[size_t(a.strip)], a.b0,
                                              s.candidates[size_t(e - 1)].b1);
    ch.region.bounds(ch.lo, ch.hi);
    s.chains.push_back(ch);
    i = e;
  }
}

void addFace(const ConvexPolygon& p, const Candidate& c, std::vector<Face>& faces) {
  Face f;
  for (int i = 0; i < p.n; ++i) f.v[i] = {p.v[i].x, p.v[i].y, heightAt(c, p.v[i])};
  f.n = p.n;
  f.normal = normalize(Vec3d{-c.ax, -c.ay, 1.0});
  f.c = dot(f.normal, f.v[0]);
  f.material = c.material;
  f.key = c.key;
  f.ground = c.strip < 0;
  faces.push_back(f);
}

// The range of s for which a + s m lies in the convex region (empty: s0 >= s1).
void clipLine(const ConvexPolygon& region, const Vec2d& a, const Vec2d& m, double& s0, double& s1) {
  for (int i = 0; i < region.n && s0 < s1; ++i) {
    const HalfPlane h = edgeHalfPlane(region, i);
    const double va = h.eval(a), vm = h.a * m.x + h.b * m.y;  // h(a + s m) = va + s vm
    if (std::abs(vm) < 1e-300) {
      if (va > 0) s1 = s0;
      continue;
    }
    const double t = -va / vm;
    if (vm > 0) s1 = std::min(s1, t);
    else s0 = std::max(s0, t);
  }
}

// Section height on the open interval just right of x (fromRight) or just
// left of it; `from` walks forward across calls with increasing x.
double sectionAt(const UnifiedSection& sec, double x, bool fromRight, size_t& from, FacetSource& src) {
  const auto& p = sec.points;
  for (size_t i = from; i + 1 < p.size(); ++i) {
    const double x0 = p[i].x, x1 = p[i + 1].x;
    if (!(x1 > x0)) continue;
    if (fromRight ? (x >= x0 && x < x1) : (x > x0 && x <= x1)) {
      from = i;
      src = sec.sources[i];
      return p[i].y + (p[i + 1].y - p[i].y) * ((x - x0) / (x1 - x0));
    }
  }
  src = FacetSource{};
  return 0.0;
}

int32_t sourceMaterial(const GrooveSurface& surf, const std::vector<Strip>& strips, FacetSource src) {
  if (src.groove < 0) return surf.surfaceMaterial;
  const GrooveProfileData& pr = surf.profiles[size_t(strips[size_t(src.groove)].profile)];
  return surf.facetMaterials[size_t(pr.firstFacet + src.facet)];
}

// The walls over one line interval: where the sections of its two sides
// differ, a vertical face from the lower to the higher one, facing the lower
// side. `material` >= 0 names a profile wall's own material; otherwise the
// wall takes the material of the higher side's facet (the cut material).
void wallsOnLine(const GrooveSurface& surf, const GrooveQuery* cull, const Section5Region& r,
                 const Vec2d& a, const Vec2d& m, double u0, double u1, int32_t material,
                 int64_t key, double tolZ, IntersectionScratch& s, GrooveCounters& counters) {
  const int n = int(s.strips.size());
  lineSection(surf, s.strips.data(), n, a, m, +1, u0, u1, s, s.sectionA);
  lineSection(surf, s.strips.data(), n, a, m, -1, u0, u1, s, s.sectionB);
  counters.lineSections += 2;
  // Breakpoints of both sides.
  std::vector<double>& xs = s.breaks;
  xs.clear();
  for (const Vec2d& p : s.sectionA.points) xs.push_back(p.x);
  for (const Vec2d& p : s.sectionB.points) xs.push_back(p.x);
  std::sort(xs.begin(), xs.end());
  const Vec2d left{-m.y, m.x};
  size_t ia = 0, ib = 0;
  for (size_t k = 0; k + 1 < xs.size(); ++k) {
    const double x0 = std::max(xs[k], u0), x1 = std::min(xs[k + 1], u1);
    if (!(x1 > x0)) continue;
    FacetSource sa, sb, tmp;
    const double a0 = sectionAt(s.sectionA, x0, true, ia, sa);
    const double a1 = sectionAt(s.sectionA, x1, false, ia, tmp);
    const double b0 = sectionAt(s.sectionB, x0, true, ib, sb);
    const double b1 = sectionAt(s.sectionB, x1, false, ib, tmp);
    const double d0 = a0 - b0, d1 = a1 - b1;
    if (std::abs(d0) <= tolZ && std::abs(d1) <= tolZ) continue;
    // Split where the jump changes sign, so each wall faces one way.
    double cuts[3] = {x0, x1, x1};
    int pieces = 1;
    if ((d0 > tolZ && d1 < -tolZ) || (d0 < -tolZ && d1 > tolZ)) {
      cuts[1] = x0 + (x1 - x0) * (d0 / (d0 - d1));
      pieces = 2;
    }
    for (int p = 0; p < pieces; ++p) {
      const double xa = cuts[p], xb = cuts[p + 1];
      auto lerpH = [&](double v0, double v1, double x) { return v0 + (v1 - v0) * ((x - x0) / (x1 - x0)); };
      const double ha = lerpH(a0, a1, xa), hb = lerpH(a0, a1, xb);
      const double ga = lerpH(b0, b1, xa), gb = lerpH(b0, b1, xb);
      const double dm = 0.5 * ((ha - ga) + (hb - gb));
      if (std::abs(dm) <= tolZ) continue;
      const bool leftHigher = dm > 0;
      const Vec2d Pa = a + m * xa, Pb = a + m * xb;
      Face f;
      auto put = [&](const Vec2d& P, double z) {
        const Vec3d v{P.x, P.y, z};
        if (f.n == 0 || dot(v - f.v[f.n - 1], v - f.v[f.n - 1]) > 0) f.v[f.n++] = v;
      };
      put(Pa, std::min(ha, ga));
      put(Pb, std::min(hb, gb));
      put(Pb, std::max(hb, gb));
      put(Pa, std::max(ha, ga));
      if (f.n > 2 && dot(f.v[f.n - 1] - f.v[0], f.v[f.n - 1] - f.v[0]) == 0) --f.n;
      if (f.n < 3) continue;
      const Vec2d out = leftHigher ? left * -1.0 : left;
      f.normal = {out.x, out.y, 0.0};
      if (cull && !r.needs(*cull, f.normal, {std::min(Pa.x, Pb.x), std::min(Pa.y, Pb.y)},
                           {std::max(Pa.x, Pb.x), std::max(Pa.y, Pb.y)}))
        continue;
      f.c = dot(f.normal, f.v[0]);
      const FacetSource top = leftHigher ? sa : sb;
      f.material = material >= 0 ? material : sourceMaterial(surf, s.strips, top);
      f.key = material >= 0 ? key : -2 - int64_t(f.material);
      f.ground = false;
      s.faces.push_back(f);
      ++counters.wallFaces;
    }
  }
}

// Each wall line once: the parts of [u0, u1] on a + s m that no earlier
// collinear line covered (two pieces' shared end line, a groove edge on
// another's end line).
int freshIntervals(const IntersectionScratch& s, const Vec2d& a, const Vec2d& m, double u0,
                   double u1, double tol, double (&out)[8][2]) {
  int n = 1;
  out[0][0] = u0;
  out[0][1] = u1;
  for (const IntersectionScratch::WallLine& w : s.wallLines) {
    if (std::abs(cross(w.m, m)) > 1e-9 || std::abs(cross(w.m, a - w.a)) > tol) continue;
    const double p0 = dot(w.a + w.m * w.s0 - a, m), p1 = dot(w.a + w.m * w.s1 - a, m);
    const double c0 = std::min(p0, p1), c1 = std::max(p0, p1);
    int k = 0;
    double next[8][2];
    for (int i = 0; i < n; ++i) {
      const double x0 = out[i][0], x1 = out[i][1];
      if (c1 <= x0 || c0 >= x1) { if (k < 8) { next[k][0] = x0; next[k][1] = x1; ++k; } continue; }
      if (c0 > x0 && k < 8) { next[k][0] = x0; next[k][1] = c0; ++k; }
      if (c1 < x1 && k < 8) { next[k][0] = c1; next[k][1] = x1; ++k; }
    }
    n = k;
    for (int i = 0; i < n; ++i) { out[i][0] = next[i][0]; out[i][1] = next[i][1]; }
    if (n == 0) break;
  }
  return n;
}

ConvexPolygon boxPolygon(const Vec2d& lo, const Vec2d& hi) {
  ConvexPolygon region;
  region.push(lo);
  region.push({hi.x, lo.y});
  region.push(hi);
  region.push({lo.x, hi.y});
  return region;
}

// The ground's faces: the region [r.lo, r.hi] minus every strip, appended.
void groundFaces(const GrooveSurface& surf, const Section5Region& r, double minArea,
                 IntersectionScratch& s, GrooveCounters& counters) {
  // The ground loses to every groove facet, so it is the region minus each
  // strip's whole extent (one subtraction per strip, not per facet).
  const ConvexPolygon region = boxPolygon(r.lo, r.hi);
  s.fragments.items.clear();
  s.fragments.items.push_back(region);
  for (const Strip& st : s.strips) {
    const GrooveProfileData& pr = surf.profiles[size_t(st.profile)];
    const ConvexPolygon whole = stripFacetRegion(region, st, st.scale * pr.bMin, st.scale * pr.bMax);
    if (whole.empty()) continue;
    counters.sectionsSubtracted += 1;
    counters.polygonClips += uint64_t(s.fragments.subtract(whole));
  }
  Candidate ground;
  ground.material = surf.surfaceMaterial;
  for (const ConvexPolygon& frag : s.fragments.items)
    if (frag.area() > 1e-12 * minArea) addFace(frag, ground, s.faces);
}

}  // namespace

void buildFaces(const GrooveSurface& surf, const GrooveQuery* cull, const Section5Region& r,
                double minArea, IntersectionScratch& s, GrooveCounters& counters) {
  s.candidates.clear();
  s.faces.clear();
  s.wallLines.clear();
  const ConvexPolygon region = boxPolygon(r.lo, r.hi);
  const Vec2d rlo = r.lo, rhi = r.hi;
  const double extent = std::max(rhi.x - rlo.x, rhi.y - rlo.y);
  const double tolZ = 1e-12 * std::max({surf.h + surf.d, extent, 1e-300});
  const double tolXY = 1e-12 * std::max(extent, 1e-300);

  Candidate groundCandidate;  // candidate 0 (buildChains starts after it)
  groundCandidate.region = region;
  groundCandidate.material = surf.surfaceMaterial;
  s.candidates.push_back(groundCandidate);
  bool protrusions = false;
  for (size_t i = 0; i < s.strips.size(); ++i) {
    const Strip& st = s.strips[i];
    const int32_t profile = st.profile;
    const GrooveProfileData& pr = surf.profiles[size_t(profile)];
    const Vec2d* p = &surf.profilePoints[size_t(pr.firstPoint)];
    for (int k = 0; k + 1 < pr.pointCount; ++k) {
      const double b0 = st.scale * p[k].x, b1 = st.scale * p[k + 1].x;
      const double w0 = st.scale * p[k].y, w1 = st.scale * p[k + 1].y;
      if (!(b1 > b0)) continue;  // a vertical wall: built below
      // Split at a zero crossing: each candidate is wholly a cut or a relief.
      double bs[3] = {b0, b1, b1};
      int parts = 1;
      if ((w0 < 0 && w1 > 0) || (w0 > 0 && w1 < 0)) {
        bs[1] = b0 + (b1 - b0) * (w0 / (w0 - w1));
        parts = 2;
      }
      const double slope = (w1 - w0) / (b1 - b0);
      for (int q = 0; q < parts; ++q) {
        Candidate c;
        c.region = stripFacetRegion(region, st, bs[q], bs[q + 1]);
        if (c.region.empty()) continue;
        const double mid = w0 + slope * (0.5 * (bs[q] + bs[q + 1]) - b0);
        c.cls = mid < 0 ? -1 : (mid > 0 ? 1 : 0);
        protrusions = protrusions || c.cls > 0;
        // z = w0 + slope (b - b0), b = B . X - B . O
        c.ax = slope * st.B.x;
        c.ay = slope * st.B.y;
        c.az = w0 - slope * (b0 + dot(st.B, st.O));
        c.strip = int32_t(i);
        c.facet = k;
        c.material = surf.facetMaterials[size_t(pr.firstFacet + k)];
        c.key = int64_t(profile) * 2 * (int64_t(1) << 32) + k;
        c.b0 = bs[q];
        c.b1 = bs[q + 1];
        c.slope = slope;
        s.candidates.push_back(c);
      }
    }
  }

  buildChains(region, s);

  // Top facets: each candidate minus where another wins, one subtraction
  // per run of another strip (buildChains); the ground (candidate 0) first.
  // Facets of one strip meet only along their breaklines, so they never
  // subtract each other.
  const int nc = int(s.candidates.size());
  for (int fi = 0; fi < nc; ++fi) {
    const Candidate& f = s.candidates[size_t(fi)];
    if (f.strip < 0) {
      groundFaces(surf, r, minArea, s, counters);
      continue;
    }
    Vec2d flo, fhi;
    f.region.bounds(flo, fhi);
    // A facet neither seen nor turned towards a light is of no use (it
    // still cuts the others, as a candidate of its chain).
    if (cull && !r.needs(*cull, Vec3d{-f.ax, -f.ay, 1.0}, flo, fhi)) continue;
    s.fragments.items.clear();
    s.fragments.items.push_back(f.region);
    for (const IntersectionScratch::Chain& ch : s.chains) {
      if (s.fragments.items.empty()) break;
      if (s.candidates[size_t(ch.first)].strip == f.strip) continue;
      if (ch.hi.x <= flo.x || ch.lo.x >= fhi.x || ch.hi.y <= flo.y || ch.lo.y >= fhi.y) continue;
      ConvexPolygon won = ch.region;
      bool wins = true;
      for (int ji = ch.first; ji < ch.end && wins && !won.empty(); ++ji) {
        HalfPlane h;
        bool all;
        wins = beats(s.candidates[size_t(ji)], ji, f, fi, flo, fhi, tolZ, h, all);
        if (wins && !all) won = clip(won, h);
      }
      if (!wins || won.empty()) continue;
      counters.sectionsSubtracted += 1;
      counters.polygonClips += uint64_t(s.fragments.subtract(won));
    }
    // Slivers where fragments meet up to rounding carry no area: dropped
    // (measured against the footprint: the region may be far larger).
    for (const ConvexPolygon& frag : s.fragments.items)
      if (frag.area() > 1e-12 * minArea) addFace(frag, f, s.faces);
  }

  // Walls where the surface jumps.
  for (size_t i = 0; i < s.strips.size(); ++i) {
    const Strip& st = s.strips[i];
    const GrooveProfileData& pr = surf.profiles[size_t(st.profile)];
    const Vec2d* p = &surf.profilePoints[size_t(pr.firstPoint)];
    auto line = [&](const Vec2d& a, const Vec2d& m, double u0, double u1, int32_t material, int64_t key) {
      clipLine(region, a, m, u0, u1);
      if (!(u1 > u0)) return;
      double fresh[8][2];
      const int nf = freshIntervals(s, a, m, u0, u1, tolXY, fresh);
      s.wallLines.push_back({a, m, u0, u1});
      for (int k = 0; k < nf; ++k)
        if (fresh[k][1] > fresh[k][0])
          wallsOnLine(surf, cull, r, a, m, fresh[k][0], fresh[k][1], material, key, tolZ, s,
                      counters);
    };
    const double L0 = std::isfinite(st.l0) ? st.l0 : -1e300, L1 = std::isfinite(st.l1) ? st.l1 : 1e300;
    for (int k = 0; k + 1 < pr.pointCount; ++k) {
      const bool vertical = p[k].x == p[k + 1].x && p[k].y != p[k + 1].y;
      // Lines where a cut meets a relief: only with protrusions around.
      const bool zeroLine = protrusions && p[k].y == 0;
      if (vertical)
        line(st.O + st.B * (st.scale * p[k].x), st.T, L0, L1,
             surf.facetMaterials[size_t(pr.firstFacet + k)],
             int64_t(st.profile) * 2 * (int64_t(1) << 32) + k);
      else if (zeroLine)
        line(st.O + st.B * (st.scale * p[k].x), st.T, L0, L1, -1, 0);
      if (protrusions && k + 1 < pr.pointCount && ((p[k].y < 0 && p[k + 1].y > 0) || (p[k].y > 0 && p[k + 1].y < 0))) {
        const double b = p[k].x + (p[k + 1].x - p[k].x) * (p[k].y / (p[k].y - p[k + 1].y));
        line(st.O + st.B * (st.scale * b), st.T, L0, L1, -1, 0);
      }
    }
    if (protrusions && p[pr.pointCount - 1].y == 0)
      line(st.O + st.B * (st.scale * p[pr.pointCount - 1].x), st.T, L0, L1, -1, 0);
    // Straight ends (and the perpendicular ends of polyline segments).
    if (std::isfinite(st.l0))
      line(st.O + st.T * st.l0, st.B, st.scale * pr.bMin, st.scale * pr.bMax, -1, 0);
    if (std::isfinite(st.l1))
      line(st.O + st.T * st.l1, st.B, st.scale * pr.bMin, st.scale * pr.bMax, -1, 0);
  }
}

}  // namespace furrow
