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

// Cut one path into pieces (line segments or cubic Bezier segments).
void addPath(const GrooveSurfaceInput& in, size_t pathIndex, size_t first, GrooveSurface& s) {
  const int32_t n = in.pathCounts[pathIndex];
  const bool cubic = in.pathCubic[pathIndex], periodic = in.pathPeriodic[pathIndex];
  GroovePath path;
  path.profile = in.pathProfiles[pathIndex];
  require(path.profile >= 0 && size_t(path.profile) < s.profiles.size(),
          "paths: profile index out of range");
  path.periodic = periodic;
  path.firstPiece = int32_t(s.pieces.size());
  auto vertex = [&](int32_t k) { return in.pathPoints[first + size_t(k % n)]; };
  auto scale = [&](int32_t k) { return in.pathScales[first + size_t(k % n)]; };
  const int32_t step = cubic ? 3 : 1;
  const int32_t pieces = cubic ? (periodic ? n / 3 : (n - 1) / 3) : (periodic ? n : n - 1);
  require(cubic ? (periodic ? n >= 3 && n % 3 == 0 : n >= 4 && (n - 1) % 3 == 0) : n >= 2,
          "paths: wrong vertex count for the curve type");
  for (int32_t k = 0; k < pieces; ++k) {
    PathPiece pc;
    pc.path = int32_t(pathIndex);
    pc.cubic = cubic;
    for (int c = 0; c <= step; ++c) {
      pc.p[c] = vertex(k * step + c);
      pc.s[c] = scale(k * step + c);
      require(std::isfinite(pc.p[c].x) && std::isfinite(pc.p[c].y) && std::isfinite(pc.s[c]) &&
                  pc.s[c] >= 0,
              "paths: non-finite vertex or negative scale");
    }
    // Duplicate vertices make zero-length segments (and a Bezier whose control
    // points coincide, a zero-length curve) that add nothing; a path made of
    // them only is no groove at all, rather than a groove of arbitrary
    // tangent at one point (docs/numerics.md).
    bool degenerate = true;
    for (int c = 1; c <= step; ++c)
      degenerate = degenerate && pc.p[c].x == pc.p[0].x && pc.p[c].y == pc.p[0].y;
    if (degenerate) continue;
    s.pieces.push_back(pc);
  }
  path.pieceCount = int32_t(s.pieces.size()) - path.firstPiece;
  s.paths.push_back(path);
}

Vec2d pieceDirection(const PathPiece& pc) { return normalize(pc.p[pc.cubic ? 3 : 1] - pc.p[0]); }

void summarise(GrooveSurface& s, const std::vector<double>& pathMaxScale) {
  bool haveDir = false;
  Vec2d dir0;
  for (size_t i = 0; i < s.paths.size(); ++i) {
    const GroovePath& path = s.paths[i];
    const GrooveProfileData& pr = s.profiles[size_t(path.profile)];
    const double m = pathMaxScale[i];
    s.w = std::max(s.w, std::max(std::abs(pr.bMin), std::abs(pr.bMax)) * m);
    s.h = std::max(s.h, pr.wMax * m);
    s.d = std::max(s.d, -pr.wMin * m);
    s.anyEnds = s.anyEnds || !path.periodic;
    for (int32_t k = path.firstPiece; k < path.firstPiece + path.pieceCount; ++k) {
      const PathPiece& pc = s.pieces[size_t(k)];
      s.curved = s.curved || pc.cubic;
      const Vec2d d = pieceDirection(pc);
      if (!haveDir) {
        dir0 = d;
        haveDir = true;
      } else if (std::abs(cross(dir0, d)) > 1e-6 || pc.cubic) {
        s.anyNonParallel = true;
        if (k > path.firstPiece) s.curved = true;  // the polyline bends
      }
      for (int c = 1; c <= (pc.cubic ? 3 : 1); ++c) s.varyingScale = s.varyingScale || pc.s[c] != pc.s[0];
    }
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
  std::vector<double> pathMaxScale(np, 0.0);
  size_t first = 0;
  for (size_t i = 0; i < np; ++i) {
    require(in.pathCounts[i] > 0 && first + size_t(in.pathCounts[i]) <= in.pathPoints.size(),
            "paths: vertices shorter than counts");
    addPath(in, i, first, s);
    for (int32_t k = 0; k < in.pathCounts[i]; ++k)
      pathMaxScale[i] = std::max(pathMaxScale[i], in.pathScales[first + size_t(k)]);
    first += size_t(in.pathCounts[i]);
  }
  summarise(s, pathMaxScale);
  s.grid.build(s.pieces, in.gridU, in.gridV, in.repeat);
  return s;
}

}  // namespace furrow
