// The geometry builder's driver: pieces, strips, the cell complex, the
// phases, then the assembled triangles (build_geometry.h).
#include "geometry/build_geometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "geometry/cell_complex.h"
#include "geometry/phases.h"
#include "geometry/pieces.h"
#include "geometry/strip.h"

namespace furrow::geometry {
namespace {

void checkProfiles(const GrooveSurfaceInput& in) {
  size_t points = 0, facets = 0;
  for (int32_t n : in.profileCounts) {
    if (n < 2) throw std::invalid_argument("profile_counts: a profile needs at least 2 points");
    points += size_t(n);
    facets += size_t(n - 1);
  }
  if (points != in.profilePoints.size())
    throw std::invalid_argument("profile_points: not the sum of profile_counts");
  if (facets != in.facetMaterials.size())
    throw std::invalid_argument("facet_materials: one material per facet needed");
}

struct CornerKey {
  uint32_t point;
  double u, v;
  bool operator==(const CornerKey& o) const { return point == o.point && u == o.u && v == o.v; }
};
struct CornerHash {
  size_t operator()(const CornerKey& k) const {
    return std::hash<double>()(k.u) * 31 + std::hash<double>()(k.v) * 17 + k.point;
  }
};

size_t stripBytes(const std::vector<Strip>& strips) {
  size_t b = strips.capacity() * sizeof(Strip);
  for (const Strip& s : strips)
    b += (s.boundary.capacity() + s.breaklines.capacity()) * sizeof(Line) +
         s.planes.capacity() * sizeof(Plane) + s.isVertical.capacity() +
         s.vertical.capacity() * sizeof(int) + s.polygon.capacity() * sizeof(Vec2d) +
         s.endSegments.capacity() * 2 * sizeof(Vec2d);
  return b;
}

}  // namespace

GrooveGeometry buildGrooveGeometry(const MeshInput& mesh, const GrooveSurfaceInput& in,
                                   double tolerance, bool keepUvs,
                                   const std::function<void(size_t)>& onPieces) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(tolerance > 0)) throw std::invalid_argument("chordal tolerance must be > 0 (UV units)");
  checkProfiles(in);
  GrooveGeometry out;
  GeometryInfo& info = out.info;
  const BaseMesh base(mesh);
  std::vector<int32_t> firstFacet, firstPoint;
  {
    int32_t point = 0, facet = 0;
    for (int32_t n : in.profileCounts) {
      firstPoint.push_back(point);
      firstFacet.push_back(facet);
      point += n;
      facet += n - 1;
    }
  }
  StraightPieces pieces = straightPieces(in, tolerance);
  if (onPieces) onPieces(pieces.size());

  // UV box of the valid triangles; repeat copies; the complex's eps.
  Vec2d lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  double scaleUv = 1.0;
  bool anyValid = false;
  for (size_t t = 0; t < base.size(); ++t) {
    if (!base.valid(t)) continue;
    anyValid = true;
    for (int c = 0; c < 3; ++c) {
      const Vec2d p = base.uv(t, c);
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
      scaleUv = std::max({scaleUv, std::abs(p.x), std::abs(p.y)});
    }
  }
  if (in.repeat && anyValid) {
    std::vector<double> reach(pieces.size());
    for (size_t k = 0; k < pieces.size(); ++k) {
      const int32_t p = pieces.profile[k];
      double width = 0;
      for (int32_t i = 0; i < in.profileCounts[size_t(p)]; ++i)
        width = std::max(width, std::abs(in.profilePoints[size_t(firstPoint[size_t(p)] + i)].x));
      reach[k] = 2.0 * width * std::max(pieces.s0[k], pieces.s1[k]);
    }
    pieces = repeatCopies(pieces, reach, lo, hi);
  }
  for (const Vec2d& p : pieces.p0) scaleUv = std::max({scaleUv, std::abs(p.x), std::abs(p.y)});

  std::vector<Strip> strips;
  strips.reserve(pieces.size());
  for (size_t k = 0; k < pieces.size(); ++k) {
    const int32_t p = pieces.profile[k];
    pieceStrips(pieces.p0[k], pieces.p1[k], pieces.s0[k], pieces.s1[k],
                in.profilePoints.data() + firstPoint[size_t(p)], in.profileCounts[size_t(p)],
                firstFacet[size_t(p)], pieces.m0[k], pieces.m1[k], strips);
  }
  info.pieces = int64_t(pieces.size());
  info.strips = int64_t(strips.size());

  // Everything the build holds, for the meter (phases add their scratch).
  std::optional<CellComplex> cx;
  std::vector<Member> winner;
  Lifted lifted;
  Welded welded;
  Triangles tris;
  std::vector<int32_t> srcTri;
  std::vector<Plane> cellPlane;  // texture-space normals need the winning planes
  std::vector<Vec3d> points;
  std::vector<uint8_t> keep;
  PeakMeter meter(
      [&] {
        return base.bytes() + stripBytes(strips) + pieces.bytes() + (cx ? cx->bytes() : 0) +
               winner.capacity() * sizeof(Member) + lifted.bytes() + welded.bytes() +
               tris.bytes() + srcTri.capacity() * 4 + cellPlane.capacity() * sizeof(Plane) +
               points.capacity() * sizeof(Vec3d) + keep.capacity() + out.bytes();
      },
      [&] {
        if (cx) cx->edges.resetPeak();
      });
  meter.note();
  pieces = StraightPieces();

  // The cell complex and its phases; what the output needs of it is kept
  // (world vertices, triangles, their base triangles and planes).
  size_t nCell = 0, nWall = 0;
  cx.emplace(1e-9 * scaleUv);
  {
    // Base triangles as cells; corners with the same point and UV are one vertex.
    std::unordered_map<CornerKey, int32_t, CornerHash> vertexOf;
    vertexOf.reserve(3 * base.size());
    for (size_t t = 0; t < base.size(); ++t) {
      if (!base.valid(t)) continue;
      int32_t verts[3];
      for (int c = 0; c < 3; ++c) {
        const Vec2d p = base.uv(t, c);
        const auto [it, added] = vertexOf.try_emplace({base.index(t, c), p.x, p.y}, 0);
        if (added) it->second = cx->addVertex(p.x, p.y);
        verts[c] = it->second;
      }
      cx->addCell(verts, 3, int32_t(t), -1);
    }
    // a node of the map: its key and value, the next pointer and the cached hash
    meter.note(vertexOf.size() * (sizeof(CornerKey) + 4 * sizeof(void*)) +
               vertexOf.bucket_count() * sizeof(void*));
  }
  info.quadtreeSplits = subdivide(*cx, strips);
  meter.note();
  carve(*cx, strips, meter);
  resolve(*cx, strips, winner, meter);
  info.merges = mergeCells(*cx, winner, base, strips, meter);
  splitTwistingJumps(*cx, winner, strips, meter);
  for (int32_t c = 0; c < int32_t(cx->cellCount()); ++c) info.cells += cx->alive(c);

  weld(*cx, winner, strips, lifted, welded, meter);
  triangulate(*cx, winner, strips, in.facetMaterials, in.surfaceMaterial, welded, lifted, tris);
  meter.note();
  nCell = tris.cell.size();
  buildWalls(*cx, winner, strips, in.facetMaterials, in.surfaceMaterial, welded, lifted, tris,
             meter);
  nWall = tris.material.size() - nCell;
  srcTri.resize(nCell + nWall);
  for (size_t i = 0; i < nCell; ++i) srcTri[i] = cx->tri(tris.cell[i]);
  for (size_t i = 0; i < nWall; ++i) srcTri[nCell + i] = lifted.tri[tris.index[3 * (nCell + i)]];
  if (base.hasNormals()) {
    cellPlane.resize(nCell);
    for (size_t i = 0; i < nCell; ++i) {
      const Member m = winner[size_t(tris.cell[i])];
      if (!m.ground()) cellPlane[i] = planeOf(strips, m);
    }
  }
  meter.note();
  // The complex, its winners and the weld are done with.
  cx.reset();
  std::vector<Member>().swap(winner);
  welded = Welded();
  std::vector<int32_t>().swap(tris.cell);
  std::vector<Strip>().swap(strips);

  // Lift to world points; passthrough triangles (no UV area) unchanged.
  const size_t nLifted = lifted.height.size();
  std::vector<size_t> passthrough;
  for (size_t t = 0; t < base.size(); ++t)
    if (!base.valid(t)) passthrough.push_back(t);
  points.resize(nLifted + 3 * passthrough.size());
  for (size_t i = 0; i < nLifted; ++i)
    points[i] = base.lift(size_t(lifted.tri[i]), lifted.uv[i], lifted.height[i]);
  for (size_t k = 0; k < passthrough.size(); ++k)
    for (int c = 0; c < 3; ++c) points[nLifted + 3 * k + size_t(c)] = base.world(passthrough[k], c);
  const size_t nTri = nCell + nWall + passthrough.size();
  for (size_t k = 0; k < passthrough.size(); ++k) {
    for (int c = 0; c < 3; ++c) tris.index.push_back(uint32_t(nLifted + 3 * k + size_t(c)));
    tris.material.push_back(in.surfaceMaterial);
  }

  // Drop triangles without area (slivers of width below eps).
  Vec3d plo{INFINITY, INFINITY, INFINITY}, phi{-INFINITY, -INFINITY, -INFINITY};
  for (const Vec3d& p : points) {
    plo = {std::min(plo.x, p.x), std::min(plo.y, p.y), std::min(plo.z, p.z)};
    phi = {std::max(phi.x, p.x), std::max(phi.y, p.y), std::max(phi.z, p.z)};
  }
  const double extent =
      points.empty() ? 1.0 : std::max(1e-30, std::max({phi.x - plo.x, phi.y - plo.y, phi.z - plo.z}));
  const double minArea2 = (1e-12 * extent) * (1e-12 * extent);  // |cross| = twice the area
  keep.resize(nTri);
  size_t kept = 0;
  for (size_t t = 0; t < nTri; ++t) {
    const Vec3d P0 = points[tris.index[3 * t]], P1 = points[tris.index[3 * t + 1]],
                P2 = points[tris.index[3 * t + 2]];
    keep[t] = length(cross(P1 - P0, P2 - P0)) > minArea2;
    kept += keep[t];
    if (keep[t] && t >= nCell && t < nCell + nWall) ++info.wallTriangles;
  }

  // The world points as float32, then each kept triangle's indices,
  // material and normals, into arrays of their exact size.
  out.points.resize(3 * points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    out.points[3 * i] = float(points[i].x);
    out.points[3 * i + 1] = float(points[i].y);
    out.points[3 * i + 2] = float(points[i].z);
  }
  out.indices.reserve(3 * kept);
  out.materials.reserve(kept);
  if (base.hasNormals()) out.normals.reserve(9 * kept);
  if (keepUvs) out.uvs.reserve(6 * kept);
  for (size_t t = 0; t < nTri; ++t) {
    if (!keep[t]) continue;
    const bool lifted3 = t < nCell + nWall;
    if (lifted3) {
      // Wound outwards, so that a renderer knows which side is inside
      // (glass, section 6): a lifted cell is a graph over the base, its
      // outward side the base's up; a wall faces its lower cell.
      uint32_t* ix = &tris.index[3 * t];
      const Vec3d nTex = t < nCell ? Vec3d{0.0, 0.0, 1.0}
                                   : Vec3d{tris.wallDir[t - nCell].y, -tris.wallDir[t - nCell].x, 0.0};
      const Vec3d outward = base.worldNormal(size_t(srcTri[t]), lifted.uv[ix[0]], nTex);
      if (dot(cross(points[ix[1]] - points[ix[0]], points[ix[2]] - points[ix[0]]), outward) < 0)
        std::swap(ix[1], ix[2]);
    }
    for (int c = 0; c < 3; ++c) out.indices.push_back(tris.index[3 * t + size_t(c)]);
    out.materials.push_back(tris.material[t]);
    if (base.hasNormals()) {
      // Each facet's texture-space normal through the interpolated frame.
      for (int c = 0; c < 3; ++c) {
        Vec3d n;
        if (!lifted3) {
          n = base.normal(passthrough[t - nCell - nWall], c);
        } else {
          const uint32_t id = tris.index[3 * t + size_t(c)];
          Vec3d nTex{0, 0, 1};
          if (t < nCell) nTex = {-cellPlane[t].gu, -cellPlane[t].gv, 1.0};
          else nTex = {tris.wallDir[t - nCell].y, -tris.wallDir[t - nCell].x, 0.0};
          n = base.worldNormal(size_t(srcTri[t]), lifted.uv[id], nTex);
        }
        out.normals.insert(out.normals.end(), {float(n.x), float(n.y), float(n.z)});
      }
    }
    if (keepUvs)
      for (int c = 0; c < 3; ++c) {
        const Vec2d p = lifted3 ? lifted.uv[tris.index[3 * t + size_t(c)]]
                                : base.uv(passthrough[t - nCell - nWall], c);
        out.uvs.insert(out.uvs.end(), {float(p.x), float(p.y)});
      }
  }
  meter.note();
  info.triangles = int64_t(kept);
  info.chordalTolerance = tolerance;
  info.peakBytes = int64_t(meter.peak());
  info.buildSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace furrow::geometry
