// Compact groove data of one grooved surface (paper section 3): profiles,
// paths as vertex lists in the schema's own float32, the common bounding
// values w, h, d and the path grid of section 4.1. Only what USD stores is
// kept, so the representation stays a small multiple of the authored data
// (Table 1 compares it with the same grooves built as triangles).
#pragma once
#include <cstdint>
#include <vector>

#include "core/collapsed_array.h"
#include "core/vec.h"
#include "grooves/path_grid.h"
#include "grooves/uv_domain.h"

namespace furrow {

struct GrooveProfileData {
  int32_t firstPoint = 0, pointCount = 0;  // into GrooveSurface::profilePoints
  int32_t firstFacet = 0;                  // into GrooveSurface::facetMaterials
  double bMin = 0, bMax = 0;               // b-range of the cross-section (unscaled)
  double wMin = 0, wMax = 0;               // deepest point (<= 0), highest peak (>= 0)
  bool flat() const { return wMin == 0 && wMax == 0; }
};

// One piece of a path as the kernel reads it, decoded from the compact
// storage into double: a line segment (p[0], p[1]) or a cubic Bezier
// (p[0..3]); scales at the same control points (the paper's f(t), a linear
// / cubic Bernstein interpolation along the piece). A value, never stored.
struct PathPiece {
  Vec2d p[4];
  double s[4] = {1, 1, 1, 1};
  bool cubic = false;
};

// kPathOpenStart / kPathOpenEnd: that end of a nonperiodic path lies on the
// base mesh's UV border, crossing it at right angles (its end facets would
// lie off the surface): the groove runs off the surface there and has no
// end (groove_borders.py, docs/grooves.md "Ends on the surface's border").
enum PathFlags : uint8_t { kPathCubic = 1, kPathPeriodic = 2, kPathOpenStart = 4, kPathOpenEnd = 8 };

// A procedural array (GrooveSet groove:array:*): copy k is the template
// path translated by (phase + k pitch) along the unit direction. The
// template is stored once, as a CSR path that is never in the grid; 4.1
// and 5.1 find the copies meeting a box analytically (array_copies.h), so
// an array costs its template plus a per-copy scale and profile.
struct GrooveArray {
  uint32_t templatePath = 0;  // CSR path
  uint32_t firstCopy = 0;     // copy 0's index among every array's copies
  int32_t count = 0;
  Vec2d dir;                  // unit
  double pitch = 0, phase = 0;
  uint32_t firstPiece = 0, pieceCount = 0;  // its live pieces in GrooveSurface::arrayPieces
  // One straight segment of constant scale and every copy of the same scale
  // and profile: the copies meeting a footprint are a periodic run, found
  // and integrated as one (docs/grooves.md, cost per footprint).
  bool uniform = false;
  Vec2d offset(long k) const { return dir * (phase + double(k) * pitch); }
};

struct GrooveSurface {
  std::vector<Vec2d> profilePoints;     // (b, w) per profile, concatenated
  std::vector<int32_t> facetMaterials;  // core material per facet (surface material resolved)
  std::vector<GrooveProfileData> profiles;
  // Paths. Path i owns vertices [pathStart[i], pathStart[i + 1]); a periodic
  // path repeats its first vertex at its end, so that every piece's control
  // points are consecutive. A piece is named by the index of its first
  // vertex (the grid lists these ids).
  std::vector<Vec2f> pathVertices;      // float32, as the schema's float2[] holds them
  CollapsedArray<float> pathScales;     // per vertex (float32, as the schema's float[])
  std::vector<uint32_t> pathStart;      // CSR offsets, pathCount() + 1 entries
  CollapsedArray<int32_t> pathProfile;  // profile per path
  CollapsedArray<uint8_t> pathFlags;    // PathFlags per path
  PathGrid grid;
  // Arrays. A copy's path id (FoundGroove::path, the groove id AOV) is
  // pathCount() + its copy index; CSR paths are their own ids.
  std::vector<GrooveArray> arrays;
  std::vector<PieceBounds> arrayPieces;  // the templates' live pieces
  CollapsedArray<float> copyScale;       // per copy, times the template's scales
  CollapsedArray<int32_t> copyProfile;   // per copy
  uint32_t copyCount = 0;
  bool repeat = false;       // groove:uvWrap = repeat: the pattern tiles with period 1
  // The base mesh's UV domain (its border), where facets exist: footprints
  // reaching its border take the polygon path, their faces clipped to it.
  UvDomain domain;
  int surfaceMaterial = -1;  // the mesh's bound material (ground facets)
  // Common bounding values (section 3), scales included: the largest
  // half-width w (max |b|), height h (max w > 0) and depth d (max -w).
  double w = 0, h = 0, d = 0;
  bool curved = false;        // some piece is a Bezier or a polyline bends
  bool varyingScale = false;  // scales differ along some path
  bool anyEnds = false;       // some nonperiodic path has an end off the UV border
  double runOff = 0;          // the pattern's bounds' diagonal (UV): how far open ends run on
  bool anyNonParallel = false;
  // Every groove is a copy of a one-segment straight template and all are
  // parallel: section 5 can only meet the copies' ends (arrayEndsNear).
  bool straightArraysOnly = false;

  size_t pathCount() const { return pathStart.empty() ? 0 : pathStart.size() - 1; }
  size_t pathIdCount() const { return pathCount() + copyCount; }
  bool cubic(size_t path) const { return pathFlags[path] & kPathCubic; }
  bool periodic(size_t path) const { return pathFlags[path] & kPathPeriodic; }
  // (runOff is 0 where the pattern's extent overflows: every end is kept.)
  bool openStart(size_t path) const { return (pathFlags[path] & kPathOpenStart) && runOff > 0; }
  bool openEnd(size_t path) const { return (pathFlags[path] & kPathOpenEnd) && runOff > 0; }
  int step(size_t path) const { return cubic(path) ? 3 : 1; }

  // The path a piece (its first vertex) belongs to: the last CSR offset at
  // or below it. A path index per piece would cost 4 bytes a piece; this
  // branch-free binary search costs ~log2(paths) conditional moves.
  uint32_t pathOfPiece(uint32_t piece) const {
    const uint32_t* base = pathStart.data();
    for (size_t n = pathStart.size() - 1; n > 1;) {  // the sentinel is never the answer
      const size_t half = n / 2;
      base = base[half] <= piece ? base + half : base;
      n -= half;
    }
    return uint32_t(base - pathStart.data());
  }

  PathPiece piece(uint32_t first, bool isCubic) const {
    PathPiece pc;
    pc.cubic = isCubic;
    const int n = isCubic ? 4 : 2;
    for (int c = 0; c < n; ++c) {
      pc.p[c] = Vec2d(pathVertices[first + uint32_t(c)]);
      pc.s[c] = pathScales[first + uint32_t(c)];
    }
    return pc;
  }

  // Is the piece the first (last) one that has a length? Zero-length pieces
  // (duplicate vertices) carry nothing, so the path's end is the first
  // vertex that moves on; usually this is one comparison.
  bool startsPath(size_t path, uint32_t first) const {
    for (uint32_t k = first; k > pathStart[path]; --k)
      if (!same(k - 1, first)) return false;
    return true;
  }
  bool endsPath(size_t path, uint32_t first) const {
    const uint32_t last = first + uint32_t(step(path));
    for (uint32_t k = last + 1; k < pathStart[path + 1]; ++k)
      if (!same(k, last)) return false;
    return true;
  }
  // The piece holds an end that section 5 renders: its path's first (last)
  // piece, the path neither periodic nor open there.
  bool closedStart(size_t path, uint32_t first) const {
    return !periodic(path) && !openStart(path) && startsPath(path, first);
  }
  bool closedEnd(size_t path, uint32_t first) const {
    return !periodic(path) && !openEnd(path) && endsPath(path, first);
  }

  size_t memoryBytes() const {
    return profilePoints.size() * sizeof(Vec2d) + facetMaterials.size() * sizeof(int32_t) +
           profiles.size() * sizeof(GrooveProfileData) + pathVertices.size() * sizeof(Vec2f) +
           pathScales.memoryBytes() + pathStart.size() * sizeof(uint32_t) +
           pathProfile.memoryBytes() + pathFlags.memoryBytes() + grid.memoryBytes() +
           arrays.size() * sizeof(GrooveArray) + arrayPieces.size() * sizeof(PieceBounds) +
           copyScale.memoryBytes() + copyProfile.memoryBytes() +
           domain.planes.size() * sizeof(HalfPlane);
  }

 private:
  bool same(uint32_t a, uint32_t b) const {
    return pathVertices[a].x == pathVertices[b].x && pathVertices[a].y == pathVertices[b].y;
  }
};

}  // namespace furrow
