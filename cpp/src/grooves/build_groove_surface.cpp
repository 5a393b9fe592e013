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
  s.pathFlags.push_back(uint8_t((cubic ? kPathCubic : 0) | (periodic ? kPathPeriodic : 0)));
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

void summarise(GrooveSurface& s, const std::vector<PieceBounds>& live) {
  for (size_t i = 0; i < s.pathCount(); ++i) {
    const GrooveProfileData& pr = s.profiles[size_t(s.pathProfile[i])];
    double lo = INFINITY, m = 0;
    for (uint32_t v = s.pathStart[i]; v < s.pathStart[i + 1]; ++v) {
      lo = std::min(lo, double(s.pathScales[v]));
      m = std::max(m, double(s.pathScales[v]));
    }
    s.w = std::max(s.w, std::max(std::abs(pr.bMin), std::abs(pr.bMax)) * m);
    s.h = std::max(s.h, pr.wMax * m);
    s.d = std::max(s.d, -pr.wMin * m);
    s.anyEnds = s.anyEnds || !s.periodic(i);
    s.varyingScale = s.varyingScale || lo != m;
  }
  bool haveDir = false;
  Vec2d dir0;
  uint32_t previousPath = UINT32_MAX;
  for (const PieceBounds& b : live) {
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

}  // namespace

GrooveSurface buildGrooveSurface(const GrooveSurfaceInput& in) {
  GrooveSurface s;
  s.repeat = in.repeat;
  s.surfaceMaterial = in.surfaceMaterial;
  addProfiles(in, s);
  const size_t np = in.pathCounts.size();
  require(in.pathProfiles.size() == np && in.pathCubic.size() == np && in.pathPeriodic.size() == np,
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
  summarise(s, live);
  s.grid.build(live, in.gridU, in.gridV, in.repeat);
  return s;
}

}  // namespace furrow
