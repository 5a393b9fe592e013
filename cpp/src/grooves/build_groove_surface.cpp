#include "grooves/build_groove_surface.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace furrow {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

void addProfiles(const GrooveSurfaceInput& in, GrooveSurface& s) {
  int32_t point = 0, facet = 0;
  for (int32_t n : in.profileCounts) {
    require(n >= 2, "profiles: a profile needs at least 2 points");
    require(size_t(point + n) <= in.profilePoints.size(), "profiles: points shorter than counts");
    GrooveProfileData p;
    p.firstPoint = point;
    p.pointCount = n;
    p.firstFacet = facet;
    p.bMin = p.bMax = in.profilePoints[size_t(point)].x;
    for (int32_t k = 0; k < n; ++k) {
      const Vec2d c = in.profilePoints[size_t(point + k)];
      require(std::isfinite(c.x) && std::isfinite(c.y), "profiles: non-finite point");
      p.bMin = std::min(p.bMin, c.x);
      p.bMax = std::max(p.bMax, c.x);
      p.wMin = std::min(p.wMin, c.y);
      p.wMax = std::max(p.wMax, c.y);
    }
    s.profiles.push_back(p);
    point += n;
    facet += n - 1;
  }
  require(size_t(facet) == in.facetMaterials.size(), "profiles: one material per facet needed");
  s.profilePoints = in.profilePoints;
  s.facetMaterials = in.facetMaterials;
}

// Store one path's vertices (float32, as the schema holds them) and list
// its pieces with their bounds for the grid.
void addPath(const GrooveSurfaceInput& in, size_t pathIndex, size_t first, GrooveSurface& s,
             std::vector<PieceBounds>& live) {
  const int32_t n = in.pathCounts[pathIndex];
  const bool cubic = in.pathCubic[pathIndex], periodic = in.pathPeriodic[pathIndex];
  const int32_t profile = in.pathProfiles[pathIndex];
  require(profile >= 0 && size_t(profile) < s.profiles.size(), "paths: profile index out of range");
  require(cubic ? (periodic ? n >= 3 && n % 3 == 0 : n >= 4 && (n - 1) % 3 == 0) : n >= 2,
          "paths: wrong vertex count for the curve type");
  require(s.pathVertices.size() + size_t(n) + 1 < UINT32_MAX, "paths: too many vertices");
  const uint32_t start = uint32_t(s.pathVertices.size());
  for (int32_t k = 0; k <= n; ++k) {  // k == n: a periodic path's closing vertex
    if (k == n && !periodic) break;
    const Vec2d v = in.pathPoints[first + size_t(k % n)];
    const double scale = in.pathScales[first + size_t(k % n)];
    const Vec2f stored{float(v.x), float(v.y)};
    require(std::isfinite(stored.x) && std::isfinite(stored.y) && std::isfinite(float(scale)) &&
                scale >= 0,
            "paths: non-finite vertex (float32) or negative scale");
    s.pathVertices.push_back(stored);
    s.pathScales.push_back(float(scale));
  }
  s.pathProfile.push_back(profile);
  const uint8_t open = in.pathOpenEnds.empty() || periodic ? 0 : in.pathOpenEnds[pathIndex];
  s.pathFlags.push_back(uint8_t((cubic ? kPathCubic : 0) | (periodic ? kPathPeriodic : 0) |
                                (open & 1 ? kPathOpenStart : 0) | (open & 2 ? kPathOpenEnd : 0)));
  s.pathStart.push_back(uint32_t(s.pathVertices.size()));
  // Duplicate vertices make zero-length segments (and a Bezier whose control
  // points coincide, a zero-length curve) that add nothing: they stay in the
  // vertex list but not in the grid, so a path made of them only is no
  // groove at all, rather than a groove of arbitrary tangent at one point
  // (docs/numerics.md).
  const uint32_t step = cubic ? 3 : 1;
  for (uint32_t v = start; v + step < s.pathStart.back(); v += step) {
    PieceBounds b;
    b.id = v;
    b.lo = b.hi = Vec2d(s.pathVertices[v]);
    for (uint32_t c = 1; c <= step; ++c) {  // a Bezier lies in its control hull
      const Vec2d p(s.pathVertices[v + c]);
      b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y)};
      b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y)};
    }
    if (b.lo.x != b.hi.x || b.lo.y != b.hi.y) live.push_back(b);
  }
}

Vec2d pieceDirection(const PathPiece& pc) { return normalize(pc.p[pc.cubic ? 3 : 1] - pc.p[0]); }

// The arrays' templates, copies and per-copy values; the templates' live
// pieces move from `live` (the grid's) to s.arrayPieces.
void addArrays(const GrooveSurfaceInput& in, GrooveSurface& s, std::vector<PieceBounds>& live) {
  const size_t na = in.arrayTemplates.size();
  require(in.arrayCounts.size() == na && in.arrayDirections.size() == na &&
              in.arrayPitches.size() == na && in.arrayPhases.size() == na,
          "arrays: per-array arrays differ in length");
  std::vector<char> isTemplate(s.pathCount(), 0);
  size_t copies = 0;
  for (size_t a = 0; a < na; ++a) {
    const int32_t t = in.arrayTemplates[a], n = in.arrayCounts[a];
    require(t >= 0 && size_t(t) < s.pathCount() && !isTemplate[size_t(t)],
            "arrays: template path index out of range or shared");
    require(n >= 1 && copies + size_t(n) < size_t(INT32_MAX) - s.pathCount(),
            "arrays: count must be >= 1 (and the copies fit in 2^31 path ids)");
    const Vec2d d = in.arrayDirections[a];
    const double len = std::hypot(d.x, d.y), pitch = in.arrayPitches[a], phase = in.arrayPhases[a];
    require(std::isfinite(len) && len > 0, "arrays: direction must be finite and non-zero");
    require(std::isfinite(pitch) && pitch > 0 && std::isfinite(phase),
            "arrays: pitch must be finite and > 0, phase finite");
    isTemplate[size_t(t)] = 1;
    GrooveArray g;
    g.templatePath = uint32_t(t);
    g.firstCopy = uint32_t(copies);
    g.count = n;
    g.dir = d * (1.0 / len);
    g.pitch = pitch;
    g.phase = phase;
    s.arrays.push_back(g);
    copies += size_t(n);
  }
  require(in.copyScales.size() == copies && in.copyProfiles.size() == copies,
          "arrays: one copy scale and one copy profile per copy needed");
  for (size_t c = 0; c < copies; ++c) {
    const double sc = in.copyScales[c];
    const int32_t pr = in.copyProfiles[c];
    require(std::isfinite(float(sc)) && sc >= 0, "arrays: non-finite or negative copy scale");
    require(pr >= 0 && size_t(pr) < s.profiles.size(), "arrays: copy profile out of range");
    s.copyScale.push_back(float(sc));
    s.copyProfile.push_back(pr);
  }
  s.copyCount = uint32_t(copies);
  s.copyScale.collapse();
  s.copyProfile.collapse();
  // Pieces of a template, in path order, per array.
  std::vector<PieceBounds> kept;
  for (GrooveArray& g : s.arrays) {
    g.firstPiece = uint32_t(s.arrayPieces.size());
    for (const PieceBounds& b : live)
      if (s.pathOfPiece(b.id) == g.templatePath) s.arrayPieces.push_back(b);
    g.pieceCount = uint32_t(s.arrayPieces.size()) - g.firstPiece;
  }
  for (const PieceBounds& b : live)
    if (!isTemplate[s.pathOfPiece(b.id)]) kept.push_back(b);
  live.swap(kept);
}

// Bounds of every array's copies (the first and last copy of each template
// piece: the offset is linear in k), for the grid's extent.
std::vector<PieceBounds> arrayExtent(const GrooveSurface& s) {
  std::vector<PieceBounds> out;
  for (const GrooveArray& g : s.arrays)
    for (uint32_t p = g.firstPiece; p < g.firstPiece + g.pieceCount; ++p)
      for (long k : {0L, long(g.count) - 1}) {
        PieceBounds b = s.arrayPieces[p];
        b.lo = b.lo + g.offset(k);
        b.hi = b.hi + g.offset(k);
        out.push_back(b);
      }
  return out;
}

// Largest and smallest scale along CSR path i.
void scaleRange(const GrooveSurface& s, size_t i, double& lo, double& hi) {
  lo = INFINITY;
  hi = 0;
  for (uint32_t v = s.pathStart[i]; v < s.pathStart[i + 1]; ++v) {
    lo = std::min(lo, double(s.pathScales[v]));
    hi = std::max(hi, double(s.pathScales[v]));
  }
}

void summarise(GrooveSurface& s, const std::vector<PieceBounds>& live,
               const std::vector<PieceBounds>& extent) {
  // w, h, d over every drawn path: the CSR paths but templates, and each
  // copy with its profile and scale factor.
  auto bound = [&](int32_t profile, double m) {
    const GrooveProfileData& pr = s.profiles[size_t(profile)];
    s.w = std::max(s.w, std::max(std::abs(pr.bMin), std::abs(pr.bMax)) * m);
    s.h = std::max(s.h, pr.wMax * m);
    s.d = std::max(s.d, -pr.wMin * m);
  };
  // How far open ends run on (their faces finite): the pattern's extent,
  // plus 2 w below. 0 (every end kept) where it overflows.
  Vec2d plo{INFINITY, INFINITY}, phi{-INFINITY, -INFINITY};
  for (const std::vector<PieceBounds>* v : {&live, &extent})
    for (const PieceBounds& b : *v) {
      plo = {std::min(plo.x, b.lo.x), std::min(plo.y, b.lo.y)};
      phi = {std::max(phi.x, b.hi.x), std::max(phi.y, b.hi.y)};
    }
  const double diagonal = plo.x <= phi.x ? length(phi - plo) : 0.0;
  s.runOff = std::isfinite(diagonal) ? diagonal : 0.0;
  std::vector<char> isTemplate(s.pathCount(), 0);
  for (const GrooveArray& g : s.arrays) isTemplate[g.templatePath] = 1;
  for (size_t i = 0; i < s.pathCount(); ++i) {
    double lo, m;
    scaleRange(s, i, lo, m);
    if (!isTemplate[i]) bound(s.pathProfile[i], m);
    s.anyEnds = s.anyEnds || !(s.periodic(i) || (s.openStart(i) && s.openEnd(i)));
    s.varyingScale = s.varyingScale || lo != m;
  }
  for (const GrooveArray& g : s.arrays) {
    double lo, m;
    scaleRange(s, g.templatePath, lo, m);
    for (uint32_t c = g.firstCopy; c < g.firstCopy + uint32_t(g.count); ++c)
      bound(s.copyProfile[c], m * double(s.copyScale[c]));
  }
  const double runOff = s.runOff + 2.0 * s.w;
  s.runOff = s.runOff > 0 && std::isfinite(runOff) ? runOff : 0.0;
  for (size_t i = 0; i < s.pathCount() && s.runOff == 0; ++i)  // no open ends after all
    s.anyEnds = s.anyEnds || !s.periodic(i);
  bool haveDir = false;
  Vec2d dir0;
  uint32_t previousPath = UINT32_MAX;
  std::vector<PieceBounds> all = live;
  all.insert(all.end(), s.arrayPieces.begin(), s.arrayPieces.end());
  for (const PieceBounds& b : all) {
    const uint32_t path = s.pathOfPiece(b.id);
    const PathPiece pc = s.piece(b.id, s.cubic(path));
    s.curved = s.curved || pc.cubic;
    const Vec2d d = pieceDirection(pc);
    if (!haveDir) {
      dir0 = d;
      haveDir = true;
    } else if (std::abs(cross(dir0, d)) > 1e-6 || pc.cubic) {
      s.anyNonParallel = true;
      if (path == previousPath) s.curved = true;  // the polyline bends
    }
    previousPath = path;
  }
}

// GrooveArray::uniform: a one-segment straight template of one scale, and
// every copy's scale and profile those of copy 0.
bool isUniform(const GrooveSurface& s, const GrooveArray& g) {
  const uint32_t v = s.pathStart[g.templatePath];
  if (s.cubic(g.templatePath) || s.periodic(g.templatePath) || g.pieceCount != 1 || s.pathStart[g.templatePath + 1] - v != 2 ||
      s.pathScales[v] != s.pathScales[v + 1])
    return false;
  for (uint32_t c = g.firstCopy + 1; c < g.firstCopy + uint32_t(g.count); ++c)
    if (s.copyScale[c] != s.copyScale[g.firstCopy] || s.copyProfile[c] != s.copyProfile[g.firstCopy])
      return false;
  return true;
}

}  // namespace

GrooveSurface buildGrooveSurface(const GrooveSurfaceInput& in) {
  GrooveSurface s;
  s.repeat = in.repeat;
  s.surfaceMaterial = in.surfaceMaterial;
  s.domain = convexDomain(in.borderA, in.borderB, in.borderTolerance);
  addProfiles(in, s);
  const size_t np = in.pathCounts.size();
  require(in.pathProfiles.size() == np && in.pathCubic.size() == np && in.pathPeriodic.size() == np &&
              (in.pathOpenEnds.empty() || in.pathOpenEnds.size() == np),
          "paths: per-path arrays differ in length");
  require(in.pathScales.size() == in.pathPoints.size(), "paths: one scale per vertex needed");
  std::vector<PieceBounds> live;
  s.pathStart.push_back(0);
  size_t first = 0;
  for (size_t i = 0; i < np; ++i) {
    require(in.pathCounts[i] > 0 && first + size_t(in.pathCounts[i]) <= in.pathPoints.size(),
            "paths: vertices shorter than counts");
    addPath(in, i, first, s, live);
    first += size_t(in.pathCounts[i]);
  }
  s.pathScales.collapse();
  s.pathProfile.collapse();
  s.pathFlags.collapse();
  addArrays(in, s, live);
  const std::vector<PieceBounds> extent = arrayExtent(s);
  summarise(s, live, extent);
  s.straightArraysOnly = !s.arrays.empty() && live.empty() && !s.anyNonParallel && !s.repeat &&
                         s.arrayPieces.size() == s.arrays.size() &&
                         std::all_of(s.arrays.begin(), s.arrays.end(), [&](const GrooveArray& g) {
                           return !s.cubic(g.templatePath) && g.pieceCount == 1 &&
                                  s.pathStart[g.templatePath + 1] - s.pathStart[g.templatePath] == 2;
                         });
  for (GrooveArray& g : s.arrays) g.uniform = isUniform(s, g);
  s.grid.build(live, in.gridU, in.gridV, in.repeat, extent);
  return s;
}

}  // namespace furrow
