// Groove paths -> straight pieces, the units the geometry builder carves
// (docs/geometry.md, surface definition).
//
// Every groove is a union of straight pieces: each polyline segment is one
// piece, a periodic path adds its closing segment, and a cubic Bezier piece
// is first tessellated within the chordal tolerance (bezierPolyline). A
// piece keeps its path's profile and the scales at its two ends (linear in
// between, as the grooves method interpolates them along a segment).
// Zero-length segments are dropped: their groove region is empty.
//
// End lines. A polyline segment ends at the lines perpendicular to it (the
// definition's straight ends; at a joint, the union of the two segments).
// The joints of a tessellated Bezier path are chords of a smooth curve,
// whose groove has neither the notch on the outer side nor the overlap on
// the inner side that perpendicular ends would make there: those joints are
// mitred, each piece ending on the bisector of the joint (m0, m1: unit
// normals of the end lines, pointing forward), unless the joint turns by
// more than 60 degrees (a corner of the path: a mitre there would be a spike).
#pragma once
#include <vector>

#include "core/vec.h"
#include "grooves/build_groove_surface.h"

namespace furrow::geometry {

struct StraightPieces {
  std::vector<Vec2d> p0, p1;     // ends, UV
  std::vector<double> s0, s1;    // scales at the ends
  std::vector<int32_t> profile;  // profile index
  std::vector<int32_t> path;     // source path index
  std::vector<Vec2d> m0, m1;     // unit normals of the start / end lines (T if perpendicular)
  size_t size() const { return p0.size(); }
  size_t bytes() const {
    return (p0.capacity() + p1.capacity() + m0.capacity() + m1.capacity()) * sizeof(Vec2d) +
           (s0.capacity() + s1.capacity()) * sizeof(double) +
           (profile.capacity() + path.capacity()) * sizeof(int32_t);
  }
  void append(const StraightPieces& o, size_t k, Vec2d shift);
};

// Polyline of one cubic piece within `tolerance` of the curve: recursive de
// Casteljau halving until every sub-curve lies within the tolerance of its
// chord (a cubic lies within 3/4 of the larger distance of its inner control
// points from the chord), at most 2^16 chords. Points and scales (cubic
// Bernstein of the four control scales, as the grooves method) are appended
// at the parameters found, the first one (t = 0) only if withFirst.
void bezierPolyline(const Vec2d control[4], const double scales[4], double tolerance,
                    bool withFirst, std::vector<Vec2d>& points, std::vector<double>& outScales);

// All straight pieces of a grooved surface (Bezier paths tessellated).
// Throws std::invalid_argument on inconsistent array sizes.
StraightPieces straightPieces(const GrooveSurfaceInput& in, double tolerance);

// groove:uvWrap = repeat: the pattern tiles with period 1 in u and v. Every
// integer-shifted copy of every piece whose influence box (its ends widened
// by reach[k], the half-width of its strip) meets the UV box [lo, hi].
StraightPieces repeatCopies(const StraightPieces& pieces, const std::vector<double>& reach,
                            Vec2d lo, Vec2d hi);

}  // namespace furrow::geometry
