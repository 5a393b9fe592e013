// The groove of one straight piece as lines and planes over UV
// (docs/geometry.md; the heightfield rule's per-groove heights).
//
// For a piece from p0 to p1 (length L, unit tangent T, B = (-T.v, T.u) to
// the left) with scales s0 -> s1 and profile points (b_k, w_k), a UV point X
// has arc parameter l = T.(X - p0), offset b = B.(X - p0) and scale
// s = s0 + (s1 - s0) l / L. It lies in the piece's groove iff 0 <= l <= L and
// s b_0 <= b <= s b_last. Over facet k (s b_k <= b <= s b_k+1, b_k < b_k+1)
//
//     h = s * profile(b / s) = s (w_k - m_k b_k) + m_k b,   m_k the facet slope,
//
// which is affine in X even when the scale varies: every facet is a plane
// and every boundary (the breaklines b = s b_k and the end lines) a straight
// line, so the groove is carved exactly by splitting convex cells. Lines are
// (a, b, c) with a unit normal: a u + b v + c is a signed distance. Planes
// are heights gu u + gv v + c.
//
// A mitred end (pieces.h) ends the strip on the joint's bisector, so a
// smooth curve's tessellation has no notches or overlaps: at constant scale
// both sides of a bisector have the same cross-section. When the scale
// varies, the main strip stops at the perpendicular on the outer side (no
// extrapolated scale) and a wedge strip at the constant end scale fills the
// outer side up to the bisector.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec.h"

namespace furrow::geometry {

struct Line {
  double a = 0, b = 0, c = 0;
  double at(double u, double v) const { return a * u + b * v + c; }
};

struct Plane {
  double gu = 0, gv = 0, c = 0;
  double at(double u, double v) const { return gu * u + gv * v + c; }
};

// One convex groove region: a profile swept along a straight frame, bounded
// by the two outer breaklines and 1-4 end half-planes (inside: value <= 0).
struct Strip {
  Vec2d p0, T, B;
  double L = 0, s0 = 0, ds = 0;     // the scale is s0 + ds l / L
  const Vec2d* profile = nullptr;   // (b_k, w_k), profileCount points
  int profileCount = 0;
  int firstFacet = 0;
  std::vector<Line> boundary;       // -g_0, g_last, then the end half-planes
  std::vector<Line> breaklines;     // g_k: b - s b_k, one per profile point
  std::vector<Plane> planes;        // per facet (unused for vertical facets)
  std::vector<uint8_t> isVertical;  // per facet: b_k == b_k+1
  std::vector<int> vertical;        // vertical facet indices
  std::vector<Vec2d> polygon;       // the strip's region
  double tLo = 0, tHi = 0, bLo = 0, bHi = 0;  // its extent in the frame
  std::vector<std::pair<Vec2d, Vec2d>> endSegments;  // polygon edges on end lines

  bool empty() const { return polygon.size() < 3; }
  bool inside(double u, double v, double eps) const;
  double scaleAt(double u, double v) const;
  double w(int k) const { return profile[k].y; }
};

// Strips of one straight piece: the main strip, and a wedge at each mitred
// end when the scale varies (m0 / m1: end-line normals, equal to T for a
// perpendicular end). Empty strips are not appended.
void pieceStrips(Vec2d p0, Vec2d p1, double s0, double s1, const Vec2d* profile,
                 int profileCount, int firstFacet, Vec2d m0, Vec2d m1, std::vector<Strip>& out);

}  // namespace furrow::geometry
