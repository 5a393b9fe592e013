// Paper 5.4-5.5: masking and shadowing with polygons, ratios by area. The
// paper projects the footprint onto each facet and the blocking facets and
// prolongations onto it; equivalently, and with one convention for every
// face, everything is projected along the view onto the UV plane, where the
// footprint polygon lives: a face's share is its projection, clipped to the
// footprint, minus the projections of the faces in front of it (masking),
// minus the shadows of the faces between it and each light, carried from
// the light's projection to the view's through the face's own plane
// (shadowing). Only faces turned towards the view can hide others and only
// faces turned towards a light can shadow (a ray that enters the solid
// leaves it through such a face), so back faces are never projected.
#include <algorithm>
#include <cmath>

#include "grooves/face_projection.h"
#include "grooves/footprint_kernel.h"

namespace furrow {
namespace {

// The shortfall from 1 at which the seen shares are taken as the whole
// footprint (5.6's stop): a few hundred ulps of the faces' rounding.
constexpr double kSeenComplete = 1e-12;

// The bounds, in the projection along the light `light`, of the fragments
// (in the view's projection) carried along the view onto face f's plane.
Box litBounds(const FragmentSet& fragments, const Face& f, const Projector& view,
              const Projector& light) {
  Box b{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};
  const Vec2d k = view.k - light.k;
  for (const ConvexPolygon& p : fragments.items)
    for (int i = 0; i < p.n; ++i) {
      const Vec2d x = p.v[i] + k * view.height(f, p.v[i]);
      b.lo = {std::min(b.lo.x, x.x), std::min(b.lo.y, x.y)};
      b.hi = {std::max(b.hi.x, x.x), std::max(b.hi.y, x.y)};
    }
  return b;
}

}  // namespace

void polygonRatios(const GrooveSurface& surf, const EffectPlan& plan, const GrooveQuery& q,
                   const ConvexPolygon& foot, double weight, IntersectionScratch& s,
                   GrooveScratch& out, GrooveCounters& counters) {
  const double footArea = foot.area();
  if (!(footArea > 0)) return;
  const size_t nf = s.faces.size();
  const Projector view(q.E);
  const double tolZ = 1e-12 * std::max(surf.h + surf.d, 1e-300);
  const double tolA = 1e-14 * footArea;
  s.viewProj.resize(nf);
  s.viewBox.resize(nf);
  s.targets.clear();
  const Box footBox = boxOf(foot);
  const ConvexPolygon footClean = withoutNearDuplicates(foot);  // clipped against every target
  for (size_t i = 0; i < nf; ++i) {
    const Face& f = s.faces[i];
    s.viewProj[i].n = 0;
    // Self-masked or edge-on (5.2); faces open at the UV border are seen
    // from behind too, through the cut (IntersectionScratch::open).
    if (!(dot(f.normal, q.E) > 0) && !s.open) continue;
    s.viewProj[i] = project(f, view);
    s.viewBox[i] = boxOf(s.viewProj[i]);
    if (!s.viewProj[i].empty() && boxesMeet(s.viewBox[i], footBox)) s.targets.push_back(int32_t(i));
  }
  const bool masking = plan.enabled(Effect::Masking), shadowing = plan.enabled(Effect::Shadowing);
  const size_t firstFacet = out.facets.size();
  double totalView = 0;
  bool lightProjected[kMaxKernelLights] = {};
  // Per light, the faces that can shadow (turned to it, not edge-on), in
  // face order: s.shadowers[shadowFirst[k], shadowEnd[k]).
  size_t shadowFirst[kMaxKernelLights] = {}, shadowEnd[kMaxKernelLights] = {};
  s.shadowers.clear();
  for (int32_t ti : s.targets) {
    // 5.6: "stop when the ratios reach 1". The faces partition what the
    // footprint sees, so once their seen shares sum to 1 every target left
    // is wholly masked (what rounding leaves is below the slivers dropped
    // against tolA), and its masking need not be computed.
    if (masking && totalView >= 1.0 - kSeenComplete) break;
    // A face seen from behind (open faces only) is taken with its plane
    // turned towards the viewer, for the depth order; what of it is seen
    // shows its unlit back (the triangles' back faces: nothing lit reaches
    // under the surface) and is counted in out.backSeen, not as a facet.
    const bool back = !(dot(s.faces[size_t(ti)].normal, q.E) > 0);
    Face turned;
    if (back) {
      turned = s.faces[size_t(ti)];
      turned.normal = turned.normal * -1.0;
      turned.c = -turned.c;
    }
    const Face& f = back ? turned : s.faces[size_t(ti)];
    const ConvexPolygon C = intersectClean(s.viewProj[size_t(ti)], footClean);
    ++counters.polygonClips;
    if (C.empty() || !(C.area() > tolA)) continue;
    s.fragments.items.clear();
    s.fragments.items.push_back(C);
    if (masking) {
      const Box Cbox = boxOf(C);
      const ConvexPolygon Cclean = withoutNearDuplicates(C);  // clipped against every occluder
      for (int32_t gi : s.targets) {
        if (s.fragments.items.empty()) break;  // wholly masked: nothing left to hide
        if (gi == ti || !boxesMeet(s.viewBox[size_t(gi)], Cbox)) continue;
        // A face wholly in front of f's plane hides its whole projection
        // (clipped by the fragments, all inside C); one wholly behind hides
        // nothing; only one across the plane needs the overlap's depth.
        const Face& g = s.faces[size_t(gi)];
        const int side = sideOf(g, f, tolZ);
        if (side < 0) continue;
        if (side > 0) {
          s.fragments.subtract(s.viewProj[size_t(gi)]);
          ++counters.polygonMaskings;
          continue;
        }
        const ConvexPolygon Q = intersectClean(s.viewProj[size_t(gi)], Cclean);
        ++counters.polygonClips;
        if (Q.empty() || !(Q.area() > tolA)) continue;
        const Vec2d c = Q.centroid();
        if (view.height(g, c) > view.height(f, c) + tolZ) {
          s.fragments.subtract(Q);
          ++counters.polygonMaskings;
        }
      }
    }
    const double rView = std::min(s.fragments.area() / footArea, 1.0);
    if (!(rView > 0)) continue;
    totalView += rView;
    if (back) {
      out.backSeen += rView * weight;
      continue;
    }
    double rLit[kMaxKernelLights];
    for (int k = 0; k < q.lightCount; ++k) {
      rLit[k] = 0;
      const Vec3d& L = q.L[k];
      if (!(L.z > 0) || !(dot(f.normal, L) > 0)) continue;  // below, or self-shadowed
      s.lit.items = s.fragments.items;
      if (shadowing) {
        const Projector light(L);
        // Every face's projection towards this light, once per footprint
        // (empty for faces turned away from it: they cannot shadow, unless
        // the faces are open at the UV border, IntersectionScratch::open).
        const size_t base = size_t(k) * nf;
        if (s.lightProj.size() < base + nf) {
          s.lightProj.resize(base + nf);
          s.lightBox.resize(base + nf);
        }
        if (!lightProjected[k]) {
          shadowFirst[k] = s.shadowers.size();
          for (size_t gi = 0; gi < nf; ++gi) {
            s.lightProj[base + gi].n = 0;
            if (s.open || dot(s.faces[gi].normal, L) > 0)
              s.lightProj[base + gi] = project(s.faces[gi], light);
            s.lightBox[base + gi] = boxOf(s.lightProj[base + gi]);
            if (!s.lightProj[base + gi].empty()) s.shadowers.push_back(int32_t(gi));
          }
          shadowEnd[k] = s.shadowers.size();
          lightProjected[k] = true;
        }
        const ConvexPolygon& Pf = s.lightProj[base + size_t(ti)];
        const Box& fBox = s.lightBox[base + size_t(ti)];
        // Culling by the footprint's projected bounds (5.4): only a face
        // whose projection meets that of f's part seen in the footprint
        // (the fragments carried along the view onto f's plane, then along
        // the light) can shadow it; f itself spans the whole region.
        const Box seenBox = litBounds(s.fragments, f, view, light);
        for (size_t j = shadowFirst[k];
             j < shadowEnd[k] && !Pf.empty() && !s.lit.items.empty(); ++j) {
          const size_t gi = size_t(s.shadowers[j]);
          const Face& g = s.faces[gi];
          const ConvexPolygon& Pg = s.lightProj[base + gi];
          if (gi == size_t(ti) || !boxesMeet(s.lightBox[base + gi], fBox) ||
              !boxesMeet(s.lightBox[base + gi], seenBox))
            continue;
          // As for masking: a face wholly on the light's side of f's plane
          // shadows f wherever their projections overlap (its whole
          // projection, carried onto f's plane, clipped by the fragments).
          const int side = sideOf(g, f, tolZ);
          if (side < 0) continue;
          const ConvexPolygon* Q = &Pg;  // the shadowing part, in the light's projection
          ConvexPolygon overlap;
          if (side == 0) {
            overlap = intersect(Pg, Pf);
            Q = &overlap;
            ++counters.polygonClips;
            if (overlap.empty() || !(overlap.area() > 1e-14 * std::max(Pf.area(), 1e-300)))
              continue;
            const Vec2d c = overlap.centroid();
            if (!(light.height(g, c) > light.height(f, c) + tolZ)) continue;
          }
          // The shadow on f's plane, seen from the view.
          ConvexPolygon onView;
          for (int v = 0; v < Q->n; ++v) {
            const Vec2d& p = Q->v[v];
            const double z = light.height(f, p);
            onView.push(view(Vec3d{p.x + light.k.x * z, p.y + light.k.y * z, z}));
          }
          double a = 0;
          for (int v = 1; v + 1 < onView.n; ++v)
            a += cross(onView.v[v] - onView.v[0], onView.v[v + 1] - onView.v[0]);
          if (a < 0) std::reverse(onView.v, onView.v + onView.n);
          s.lit.subtract(onView);
          ++counters.polygonShadowings;
        }
      }
      rLit[k] = std::min(s.lit.area() / footArea, rView);
    }
    // Seen through its visible fragments' centroid (relative to F): where
    // its view rays and light points are (FacetContribution::seenSum).
    const Vec2d seen = q.F + (q.facetHeights && !f.ground ? s.fragments.centroid() : Vec2d{});
    accumulateFacet(out, firstFacet, f.ground ? -1 : f.key, f.ground ? Vec3d{0, 0, 1} : f.normal,
                    f.material, seenHeight(f, q.facetHeights), seen, rView, rLit, q.lightCount,
                    weight);
  }
  // The faces partition the footprint; rounding may leave the sum a few ulps
  // above 1, which must not brighten the pixel.
  if (totalView > 1.0) {
    const double k = 1.0 / totalView;
    out.backSeen *= k;
    for (size_t i = firstFacet; i < out.facets.size(); ++i) {
      FacetContribution& fc = out.facets[i];
      fc.rView *= k;
      for (int l = 0; l < q.lightCount; ++l) out.rLit[size_t(fc.litOffset + l)] *= k;
    }
  }
}

}  // namespace furrow
