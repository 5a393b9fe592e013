// The polygon path's faces clipped to the surface's UV domain D
// (uv_domain.h), the geometry method's rule: a facet exists only where its
// own UV position lies inside D. Clipping each face by the vertical
// half-spaces over D's lines happens before any projection (5.4), so what
// lies beyond D neither shows nor masks nor shadows (a wall beyond the
// border hides nothing), while the footprint itself stays whole: a ray that
// crosses w = 0 just outside D still meets the facets inside it through an
// open notch, and the part of the footprint that meets none is the
// remainder polygonRatios leaves (1 - sum r_i, docs/grooves.md "The
// surface's UV border").
#include <algorithm>
#include <cmath>

#include "grooves/intersections.h"

namespace furrow {

bool stripsCrossBorder(const GrooveSurface& surf, const std::vector<HalfPlane>& planes,
                       const Section5Region& r, const std::vector<Strip>& strips) {
  ConvexPolygon box;
  box.push(r.lo);
  box.push({r.hi.x, r.lo.y});
  box.push(r.hi);
  box.push({r.lo.x, r.hi.y});
  for (const Strip& st : strips) {
    const GrooveProfileData& pr = surf.profiles[size_t(st.profile)];
    // The band st.scale [bMin, bMax] across the strip, [l0, l1] along it.
    const double bo = dot(st.B, st.O), to = dot(st.T, st.O);
    ConvexPolygon band = clip(box, {st.B.x, st.B.y, -bo - st.scale * pr.bMax});
    band = clip(band, {-st.B.x, -st.B.y, bo + st.scale * pr.bMin});
    if (std::isfinite(st.l1)) band = clip(band, {st.T.x, st.T.y, -to - st.l1});
    if (std::isfinite(st.l0)) band = clip(band, {-st.T.x, -st.T.y, to + st.l0});
    for (int k = 0; k < band.n; ++k)
      for (const HalfPlane& h : planes)
        if (h.eval(band.v[k]) > 0) return true;
  }
  return false;
}

void clipFacesToDomain(const std::vector<HalfPlane>& planes, std::vector<Face>& faces) {
  union Buffer {
    Vec3d v[ConvexPolygon::kMaxVertices];
    Buffer() {}
  } bufA, bufB;
  size_t kept = 0;
  for (size_t i = 0; i < faces.size(); ++i) {
    Face& f = faces[i];
    bool outside = false, cut = false;
    for (const HalfPlane& h : planes) {
      bool in = true, out = true;
      for (int k = 0; k < f.n; ++k) {
        const double d = h.eval({f.v[k].x, f.v[k].y});
        in = in && d <= 0;
        out = out && d >= 0;
      }
      if (out && !in) outside = true;  // on the far side (touching it at most)
      cut = cut || !in;
    }
    if (outside) continue;
    if (cut) {
      Vec3d *v = bufA.v, *w = bufB.v;
      int n = f.n;
      std::copy(f.v, f.v + n, v);
      for (const HalfPlane& h : planes) {
        if (n < 3) break;
        n = cutVertical(v, n, w, h);
        std::swap(v, w);
      }
      if (n < 3) continue;
      std::copy(v, v + n, f.v);
      f.n = n;
    }
    if (kept != i) faces[kept] = f;
    ++kept;
  }
  faces.resize(kept);
}

}  // namespace furrow
