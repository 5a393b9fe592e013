// Paper 5.6, the two-segment alternative to 5.4-5.5's polygons: "the axes
// A1 and A2 of the footprint" are each "a 3D oriented segment", clipped by
// the faces, masked and shadowed by the same occluders as the polygon, and
// a face's ratio r_i is the length left over the segment's length. The
// faces are those the polygon path uses (footprintFaces, with the face
// cache); so is the convention of polygon_occlusion.cpp: everything is
// projected along the view onto the UV plane, where the footprint lies.
// The footprint is the parallelogram F +- A1 +- A2, so its two mid-lines
// are the ray-differential axes themselves: segment a is t A_a, t in
// [-1, 1], uniform in t as the polygon is uniform in area.
//
// The two axes' reflections are combined by Jones and Perry's weighting:
// an axis weighs the sum of sin^2(alpha) over the edges it crosses (face
// outlines, occluders' and shadows' boundaries), alpha measured in the
// pixel's frame, where the two segments are perpendicular; an axis that
// runs along the edges learns little about them and counts less. When
// neither axis crosses an edge (the footprint lies within one face) the
// two are equal and weigh one half each. The paper reports ~40% less time
// than polygons and errors that grow as the viewer moves away (faces
// between the two lines are missed): docs/accuracy.md has our figures.
#include <algorithm>
#include <cmath>

#include "grooves/face_projection.h"
#include "grooves/footprint_kernel.h"

namespace furrow {
namespace {

// Closed box overlap: an axis along a pixel axis has a box of zero width,
// and a face whose outline it runs along must still be clipped.
bool boxesTouch(const Box& a, const Box& b) {
  return !(a.hi.x < b.lo.x || a.lo.x > b.hi.x || a.hi.y < b.lo.y || a.lo.y > b.hi.y);
}

Box segmentBox(const Vec2d& a, const Vec2d& b) {
  return {{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}};
}

// The pixel's frame: a UV offset x A1 + y A2 from the footprint centre is
// (x, y) there, so a UV direction e maps by [A1 A2]^-1.
EdgeWeight pixelFrame(const GrooveQuery& q, int axis) {
  const double det = cross(q.A1, q.A2);  // > 0 in magnitude: the footprint has area
  EdgeWeight w;
  w.m00 = q.A2.y / det;
  w.m01 = -q.A2.x / det;
  w.m10 = -q.A1.y / det;
  w.m11 = q.A1.x / det;
  w.axis = axis;
  return w;
}

// Light-plane directions on face f carried to the view plane, then to the
// pixel's frame. A view-plane point p lies over the point of f at height
// z(p) = (c - n_uv . p) / den (Projector::height), which the light projects
// to p + z(p) u, u = k_view - k_light: directions map by I - u w^T, w =
// n_uv / den, inverted by Sherman-Morrison. A degenerate map (f seen
// edge-on from the light) gives no weight.
EdgeWeight lightFrame(const EdgeWeight& frame, const Vec2d& u, const Vec2d& w) {
  EdgeWeight out = frame;
  const double g = 1 - dot(w, u);
  if (!(std::abs(g) > 1e-12)) {
    out.m00 = out.m01 = out.m10 = out.m11 = 0;
    return out;
  }
  const double a00 = 1 + u.x * w.x / g, a01 = u.x * w.y / g;
  const double a10 = u.y * w.x / g, a11 = 1 + u.y * w.y / g;
  out.m00 = frame.m00 * a00 + frame.m01 * a10;
  out.m01 = frame.m00 * a01 + frame.m01 * a11;
  out.m10 = frame.m10 * a00 + frame.m11 * a10;
  out.m11 = frame.m10 * a01 + frame.m11 * a11;
  return out;
}

// Two faces that are pieces of one facet (the convex fragments the faces
// are built as, split along lines that are no edge of the image), merged as
// accumulateFacet merges them.
bool sameFacet(const Face& a, const Face& b) {
  if (a.ground || b.ground) return a.ground == b.ground;
  const Vec3d d = a.normal - b.normal;
  return a.key == b.key && dot(d, d) <= 1e-12;
}

}  // namespace

void segmentRatios(const GrooveSurface& surf, const EffectPlan& plan, const GrooveQuery& q,
                   double weight, IntersectionScratch& s, GrooveScratch& out) {
  SegmentScratch& g = s.segments;
  const size_t nf = s.faces.size();
  const Projector view(q.E);
  const double tolZ = 1e-12 * std::max(surf.h + surf.d, 1e-300);
  const Vec2d centre{0, 0};
  // Every face turned towards the view, projected once for both axes.
  s.viewProj.resize(nf);
  s.viewBox.resize(nf);
  for (size_t i = 0; i < nf; ++i) {
    s.viewProj[i].n = 0;
    if (!(dot(s.faces[i].normal, q.E) > 0)) continue;  // self-masked or edge-on (5.2)
    s.viewProj[i] = withoutNearDuplicates(project(s.faces[i], view));
    s.viewBox[i] = boxOf(s.viewProj[i]);
  }
  const bool masking = plan.enabled(Effect::Masking), shadowing = plan.enabled(Effect::Shadowing);
  bool lightProjected[kMaxKernelLights] = {};
  g.entries.clear();
  g.lits.clear();
  double crossed[2] = {0, 0}, total[2] = {0, 0};
  size_t axisEnd[2] = {0, 0};
  g.clips.resize(nf);
  for (int axis = 0; axis < 2; ++axis) {
    const Vec2d d = axis == 0 ? q.A1 : q.A2;
    const EdgeWeight frame = pixelFrame(q, axis);
    const Box box = segmentBox(d * -1.0, d);
    g.targets.clear();
    g.starts.clear();
    for (size_t i = 0; i < nf; ++i) {
      g.clips[i] = SegmentSpan{};
      if (s.viewProj[i].empty() || !boxesTouch(s.viewBox[i], box)) continue;
      g.clips[i] = clipSegment(s.viewProj[i], centre, d, -1, 1, frame);
      if (!g.clips[i].empty()) g.targets.push_back(int32_t(i));
    }
    for (int32_t ti : g.targets) {
      const Face& f = s.faces[size_t(ti)];
      const SegmentSpan& own = g.clips[size_t(ti)];
      g.visible.clear();
      g.visible.push_back(own);
      // Masking: as for polygons (polygon_occlusion.cpp), a face wholly in
      // front of f's plane hides f wherever their projections overlap, one
      // across it where it is nearer over the overlap (the order of two
      // faces of a heightfield is constant there: decided at its middle).
      for (size_t j = 0; masking && j < g.targets.size() && !g.visible.empty(); ++j) {
        const int32_t gi = g.targets[j];
        const SegmentSpan& c = g.clips[size_t(gi)];
        const double lo = std::max(c.lo, own.lo), hi = std::min(c.hi, own.hi);
        if (gi == ti || !(hi - lo > 1e-12)) continue;
        const Face& o = s.faces[size_t(gi)];
        const int side = sideOf(o, f, tolZ);
        if (side < 0) continue;
        if (side == 0) {
          const Vec2d m = d * (0.5 * (lo + hi));
          if (!(view.height(o, m) > view.height(f, m) + tolZ)) continue;
        }
        subtractSpan(g.visible, c, false, g.tmp);
      }
      const double rView = spansLength(g.visible) / 2;
      if (!(rView > 0)) continue;
      total[axis] += rView;
      double mid = 0;  // the visible spans' mean parameter along the axis
      for (const SegmentSpan& v : g.visible) {
        g.starts.push_back({v.lo, v.wLo, ti});
        mid += 0.5 * (v.lo + v.hi) * (v.hi - v.lo);
      }
      g.entries.push_back({ti, rView, g.lits.size(), d * (mid / (2 * rView))});
      g.lits.resize(g.lits.size() + size_t(q.lightCount), 0.0);
      for (int k = 0; k < q.lightCount; ++k) {
        const Vec3d& L = q.L[k];
        double& rLit = g.lits[g.entries.back().litOffset + size_t(k)];
        if (!(L.z > 0) || !(dot(f.normal, L) > 0)) continue;  // below, or self-shadowed
        if (!shadowing) {
          rLit = rView;
          continue;
        }
        const Projector light(L);
        const size_t base = size_t(k) * nf;
        if (s.lightProj.size() < base + nf) {
          s.lightProj.resize(base + nf);
          s.lightBox.resize(base + nf);
        }
        if (!lightProjected[k]) {  // once per footprint, for both axes
          for (size_t i = 0; i < nf; ++i) {
            s.lightProj[base + i].n = 0;
            if (s.open || dot(s.faces[i].normal, L) > 0)  // open: IntersectionScratch::open
              s.lightProj[base + i] = withoutNearDuplicates(project(s.faces[i], light));
            s.lightBox[base + i] = boxOf(s.lightProj[base + i]);
          }
          lightProjected[k] = true;
        }
        // The axis on f's plane seen from the light: Q(t) = Q0 + t Qd.
        const Vec2d u = view.k - light.k;
        const double den = f.normal.x * view.k.x + f.normal.y * view.k.y + f.normal.z;
        const Vec2d w{f.normal.x / den, f.normal.y / den};
        const Vec2d Q0 = u * view.height(f, centre), Qd = d - u * dot(w, d);
        const EdgeWeight lw = lightFrame(frame, u, w);
        const double vlo = g.visible.front().lo, vhi = g.visible.back().hi;
        const Box qBox = segmentBox(Q0 + Qd * vlo, Q0 + Qd * vhi);
        g.lit = g.visible;
        for (size_t gi = 0; gi < nf && !g.lit.empty(); ++gi) {
          const ConvexPolygon& Pg = s.lightProj[base + gi];
          if (gi == size_t(ti) || Pg.empty() || !boxesTouch(s.lightBox[base + gi], qBox)) continue;
          const Face& o = s.faces[gi];
          const int side = sideOf(o, f, tolZ);
          if (side < 0) continue;
          const SegmentSpan c = clipSegment(Pg, Q0, Qd, vlo, vhi, lw);
          if (c.empty()) continue;
          if (side == 0) {
            const Vec2d m = Q0 + Qd * (0.5 * (c.lo + c.hi));
            if (!(light.height(o, m) > light.height(f, m) + tolZ)) continue;
          }
          subtractSpan(g.lit, c, true, g.tmp);
        }
        rLit = std::min(spansLength(g.lit) / 2, rView);
        for (const SegmentSpan& l : g.lit)
          crossed[axis] += (l.shadowLo ? l.wLo : 0) + (l.shadowHi ? l.wHi : 0);
      }
    }
    axisEnd[axis] = g.entries.size();
    // Each boundary of the view's partition of the axis is the start of
    // exactly one visible span: an edge crossed where the facet seen
    // changes there (0 at the axis's own start).
    std::sort(g.starts.begin(), g.starts.end());
    for (size_t i = 0; i < g.starts.size(); ++i)
      if (i == 0 || !sameFacet(s.faces[size_t(g.starts[i].face)],
                               s.faces[size_t(g.starts[i - 1].face)]))
        crossed[axis] += g.starts[i].w;
  }
  // Jones-Perry: each axis weighs its crossings' sin^2 (equal weights when
  // neither crosses an edge); within an axis the faces partition it, and
  // rounding may leave their sum a few ulps above 1.
  const double sum = crossed[0] + crossed[1];
  const double axisWeight[2] = {sum > 0 ? crossed[0] / sum : 0.5, sum > 0 ? crossed[1] / sum : 0.5};
  const size_t firstFacet = out.facets.size();
  for (size_t e = 0; e < g.entries.size(); ++e) {
    const int axis = e < axisEnd[0] ? 0 : 1;
    const SegmentScratch::Entry& en = g.entries[e];
    const Face& f = s.faces[size_t(en.face)];
    const double k = weight * axisWeight[axis] / std::max(total[axis], 1.0);
    accumulateFacet(out, firstFacet, f.ground ? -1 : f.key, f.ground ? Vec3d{0, 0, 1} : f.normal,
                    f.material, seenHeight(f, q.facetHeights), q.F + en.seen, en.rView,
                    g.lits.data() + en.litOffset, q.lightCount, k);
  }
}

}  // namespace furrow
