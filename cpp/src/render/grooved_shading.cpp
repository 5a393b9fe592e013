#include "render/grooved_shading.h"

#include <algorithm>
#include <cmath>

#include "render/direct_lighting.h"
#include "render/material_eval.h"

namespace furrow {
namespace {

// Texture space (U, V, W) maps to world by M = [dP/du, dP/dv, s W]: a groove
// height w (UV units) is the world height w * s (docs/conventions.md).
// Directions go to texture space by M^-1, normals back by M^-T.
struct TextureFrame {
  Vec3d col[3];      // M's columns
  double inv[3][3];  // M^-1
  bool valid = false;

  // W is the surface's outward normal: seen from within its solid (glass,
  // section 6) the view has E.w < 0 and the grooves open away from it.
  explicit TextureFrame(const SurfaceInteraction& si)
      : col{si.dpdu, si.dpdv, (si.frontFacing ? si.ns : -si.ns) * si.uvToWorldScale()} {
    const Vec3d r0 = cross(col[1], col[2]), r1 = cross(col[2], col[0]), r2 = cross(col[0], col[1]);
    const double det = dot(col[0], r0);
    if (!(std::abs(det) > 1e-300)) return;
    const double k = 1.0 / det;
    const Vec3d rows[3] = {r0 * k, r1 * k, r2 * k};
    for (int i = 0; i < 3; ++i) {
      inv[i][0] = rows[i].x;
      inv[i][1] = rows[i].y;
      inv[i][2] = rows[i].z;
    }
    valid = true;
  }
  // Section 6: G = M^T M and G^-1 = M^-1 M^-T (facet_optics.h).
  TextureMetric metric() const {
    TextureMetric m;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        m.g[i][j] = dot(col[i], col[j]);
        m.gInv[i][j] = inv[i][0] * inv[j][0] + inv[i][1] * inv[j][1] + inv[i][2] * inv[j][2];
      }
    return m;
  }
  Vec3d vectorToWorld(const Vec3d& d) const {
    return normalize(col[0] * d.x + col[1] * d.y + col[2] * d.z);
  }
  Vec3d toTexture(const Vec3d& w) const {
    return normalize(Vec3d{inv[0][0] * w.x + inv[0][1] * w.y + inv[0][2] * w.z,
                           inv[1][0] * w.x + inv[1][1] * w.y + inv[1][2] * w.z,
                           inv[2][0] * w.x + inv[2][1] * w.y + inv[2][2] * w.z});
  }
  // dP/du (axis 0) or dP/dv (axis 1) along a facet plane of texture-space
  // normal n seen as a height field w(u, v) over UV: M (1, 0, -n.u / n.w).
  Vec3d alongFacet(const Vec3d& n, int axis) const {
    return col[axis] + col[2] * (-(axis == 0 ? n.x : n.y) / n.z);
  }
  Vec3d normalToWorld(const Vec3d& n) const {
    return normalize(Vec3d{inv[0][0] * n.x + inv[1][0] * n.y + inv[2][0] * n.z,
                           inv[0][1] * n.x + inv[1][1] * n.y + inv[2][1] * n.z,
                           inv[0][2] * n.x + inv[1][2] * n.y + inv[2][2] * n.z});
  }
};

// The footprint of a hit in texture space, seen from the viewer (no lights).
GrooveQuery viewQuery(const SurfaceInteraction& si, const TextureFrame& frame) {
  GrooveQuery q;
  q.F = si.uv;
  q.A1 = si.duvdx;
  q.A2 = si.duvdy;
  q.E = frame.toTexture(si.wo);
  return q;
}

}  // namespace

GroovedRadiance shadeGrooved(const Scene& scene, const GrooveSurface& surface,
                             const GrooveSettings& settings, const EffectPlan& plan,
                             const SurfaceInteraction& si, const PixelFilter* filter,
                             const Vec3d& ddx, const Vec3d& ddy, const LightSample* lights,
                             int n, int bounces, Rng& rng, RTCScene rtc,
                             GrooveScratch& scratch, FootprintMaterials& materials,
                             GrooveCounters& counters, uint64_t& shadowRays) {
  GroovedRadiance out;
  const TextureFrame frame(si);
  if (!frame.valid) return out;
  Vec3d L[kMaxKernelLights];
  const int nl = std::min(n, kMaxKernelLights);
  for (int k = 0; k < nl; ++k) L[k] = frame.toTexture(lights[k].wi);
  const TextureMetric metric = frame.metric();
  GrooveQuery q = viewQuery(si, frame);
  q.L = L;
  q.lightCount = nl;
  q.metric = &metric;
  q.bounces = bounces;
  q.filter = filter;
  q.rng = &rng;
  // Every light needs the facets' heights: a finite one is evaluated there,
  // and any light's cast shadow is traced from there (below); so does a
  // textured facet, looked up where it is seen.
  materials.begin(scene, si);
  const auto textured = [&] {
    if (materials.varies(surface.surfaceMaterial)) return true;
    for (const int32_t m : surface.facetMaterials)
      if (materials.varies(m)) return true;
    return false;
  };
  q.facetHeights = si.frontFacing && (nl > 0 || textured());
  if (!evaluateFootprint(surface, settings, plan, q, scratch, counters)) return out;
  out.plain = false;

  // Adds one facet seen from wo with normal N (world), covering `ratio` of
  // the footprint and `lit[k]` of it lit by light k. A facet is lit from
  // where it is: `at` (world, from si.p), where the view ray through the
  // point it is seen through reaches the facet's height. A light at a
  // finite distance keeps its sample point, so the direction turns and the
  // irradiance goes by the inverse square of the distance (a point light
  // 0.25 above a floor 0.01 deep: 8% less). The kernel's occlusion keeps
  // the footprint's one direction per light (the paper's 4.3), which only
  // sees the grooves.
  //
  // The paper evaluates 4.4 with the footprint's one view direction and
  // light point. A groove crossing an elongated footprint off its centre
  // (a grazing view: a pixel's footprint 3.6 times longer than wide at 16
  // degrees) is seen along rays up to half a pixel's angle away, and lit
  // from points up to half the footprint away; a narrow GGX lobe (alpha
  // 0.09) changes by up to ~20% per degree the light turns, so the glint
  // of a lone scratch came out 5-12% off per pixel, bright on one side of
  // its peak and dark on the other (docs/accuracy.md, stop 10). Each facet is therefore seen
  // along the ray through its own seen point (FacetContribution::seenSum),
  // the differential rays interpolated there, and lit from below that
  // point. The ground is seen through the rest of the footprint: the
  // point that keeps the seen points' r_view-weighted mean at the centre
  // (the footprint's own), so that a view or light varying linearly over
  // the footprint sums to the centre's evaluation as before, whatever the
  // grooves cover (with the ground at the centre and only the grooves
  // moved, a joint under fig16's lamp in a top view shifted 0.6% of a
  // pixel's light to its row neighbour). No groove facet: the centre, as
  // the plain surface around it.
  const double slope = 1.0 / std::max(q.E.z, 1e-2);  // the centre view ray's run per unit of height
  const double det = si.duvdx.x * si.duvdy.y - si.duvdy.x * si.duvdx.y;
  double groundView = 0;
  Vec2d moment;  // sum over groove facets of r_view (seen point - centre)
  for (const FacetContribution& f : scratch.facets) {
    if (f.ground) groundView += f.rView;
    else moment += (f.seenAt(si.uv) - si.uv) * f.rView;
  }
  const Vec2d groundOffset = groundView > 0 ? moment * (-1.0 / groundView) : Vec2d{};
  struct Seen {
    Vec3d wo;     // towards the viewer (world)
    Vec3d along;  // from si.p to where the view ray crosses the surface's plane
    Vec2d uv;     // that point's UV
    double slope; // the view ray's run per unit of height, texture space
    Vec3d E;      // wo in texture space
  };
  const auto seenAt = [&](const FacetContribution* f) {
    Seen v{si.wo, Vec3d{}, si.uv, slope, q.E};
    if (!f || !(std::abs(det) > 1e-300)) return v;
    const Vec2d off = f->ground ? groundOffset : f->seenAt(si.uv) - si.uv;
    // off = a duvdx + b duvdy: the footprint's own coordinates, clamped to
    // |a|, |b| <= 1 (a hostile footprint's clipping may leave its point
    // anywhere, or not finite: the centre then).
    double a = (off.x * si.duvdy.y - si.duvdy.x * off.y) / det;
    double b = (si.duvdx.x * off.y - off.x * si.duvdx.y) / det;
    if (!(std::isfinite(a) && std::isfinite(b))) return v;
    a = std::clamp(a, -1.0, 1.0);
    b = std::clamp(b, -1.0, 1.0);
    if (a == 0 && b == 0) return v;
    const Vec3d dir = ddx * a + ddy * b - si.wo;
    if (!(dot(dir, dir) > 0)) return v;
    v.wo = normalize(dir) * -1.0;
    v.along = si.dpdx * a + si.dpdy * b;
    v.uv = si.uv + si.duvdx * a + si.duvdy * b;
    v.E = frame.toTexture(v.wo);
    v.slope = 1.0 / std::max(v.E.z, 1e-2);
    return v;
  };
  // Shadows cast by the rest of the scene: a facet below the surface sends
  // its own shadow ray, from where the ray from its point towards the light
  // leaves the surface's plane, d / tan(elevation) from the footprint's
  // point for a facet d deep (under a light 10 degrees high, 5.7 d): the
  // cast shadow on a joint's lit wall is shifted by that much, as on the
  // geometry method's triangles. Offsets within an eighth of the
  // footprint's narrow half-axis keep the footprint's own ray (no pixel
  // sample resolves less: 16 edge strata are a quarter of the pixel).
  const double sameRay = 0.125 * std::sqrt(std::min(dot(si.dpdx, si.dpdx), dot(si.dpdy, si.dpdy)));
  const auto castShadowed = [&](const LightSample& l, const Vec3d& lift, const Vec3d& wi,
                                double reach) {
    // A peak above the plane sends its ray from the facet itself (t = 0).
    const double below = -dot(lift, si.ng);
    double t = 0;
    if (below > 0) {
      const double up = dot(wi, si.ng);
      if (!(up > 0)) return true;  // the light is not above the plane where the facet is
      t = below / up;
    }
    const Vec3d origin = si.p + lift + wi * t;
    if (length(origin - si.p) <= sameRay) return l.occluded;
    ++counters.facetShadowRays;
    return shadowRayBlocked(rtc, origin, si.ng, wi, reach - t, shadowRays);
  };
  const auto facet = [&](Rgb& acc, const PreviewSurface& m, const Vec3d& N, const Seen& v,
                         double height, double ratio, const double* lit) {
    acc += m.emissiveColor * float(ratio);
    // Seen from within the solid (glass), facets keep the hit's depth.
    const double h = si.frontFacing ? height : 0.0;
    // The cast shadow's ray leaves from below the footprint's centre, as
    // before (one ray per pixel resolves no finer than the centre's).
    const Vec3d lift = (frame.col[0] * (q.E.x * slope) + frame.col[1] * (q.E.y * slope) +
                        frame.col[2]) * h;
    const Vec3d at = v.along + (frame.col[0] * (v.E.x * v.slope) +
                                frame.col[1] * (v.E.y * v.slope) + frame.col[2]) * h;
    const bool displaced = h != 0 || v.along.x != 0 || v.along.y != 0 || v.along.z != 0;
    for (int k = 0; k < nl; ++k) {
      if (!(lit[k] > 0) || (h == 0 && lights[k].occluded)) continue;
      Vec3d wi = lights[k].wi;
      double reach = lights[k].distance;
      float falloff = 1.0f;
      if (displaced && std::isfinite(lights[k].distance)) {
        const Vec3d toLight = wi * lights[k].distance - at;
        const double d = length(toLight);
        if (d > 0) {
          wi = toLight / d;
          reach = d;
          falloff = float(lights[k].distance * lights[k].distance / (d * d));
        }
      }
      if (h != 0 && castShadowed(lights[k], lift, wi, reach)) continue;
      const BrdfTerms b = evalPreviewSurface(m, N, v.wo, wi);
      acc += (b.diffuse * lights[k].diffuse + b.specular * lights[k].specular) *
             lights[k].irradiance * (falloff * float(lit[k]));
    }
  };
  // A facet's shading normal (world). A normal map bends it in the facet's
  // own frame, as on the geometry method's triangles: the hit's on ground
  // facets, the facet plane's over UV on groove facets (vertical walls have
  // no UV frame and keep their normal, as do their triangles).
  const auto shadingNormal = [&](const MaterialSample& m, bool ground, const Vec3d& nTex) {
    if (ground) return m.bends ? bentNormal(m.tangentNormal, si.ns, si.ng, si.dpdu, si.dpdv) : si.ns;
    const Vec3d n = frame.normalToWorld(nTex);
    if (!m.bends || !(std::abs(nTex.z) > 1e-9 * length(nTex))) return n;
    return bentNormal(m.tangentNormal, n, n, frame.alongFacet(nTex, 0), frame.alongFacet(nTex, 1));
  };
  // A facet's material where the facet is seen: the view ray through its
  // seen point (uv) reaches its height h over uv + E_uv h / E_w, the UV
  // point its seen part lies over (the `at` of its lights above); a
  // constant material is the same everywhere (looked up once).
  MaterialSample moved;
  for (const FacetContribution& f : scratch.facets) {
    const double h = si.frontFacing ? f.height : 0.0;
    const Seen v = seenAt(&f);
    const MaterialSample& m =
        h == 0 ? materials.get(f.material)
               : materials.at(f.material, v.uv + Vec2d{v.E.x, v.E.y} * (h * v.slope), moved);
    facet(out.radiance, m.surface, shadingNormal(m, f.ground, f.normal), v, f.height, f.rView,
          scratch.rLit.data() + f.litOffset);  // (no lights: an empty vector's data)
  }
  // Section 6.1 (and 6.3): the facets the beams meet, lit by the same light
  // samples.
  for (const BeamHit& h : scratch.beams.hits) {
    const MaterialSample& m = materials.get(h.material);
    Rgb seen;
    Seen v = seenAt(nullptr);
    v.wo = frame.vectorToWorld(h.wo);
    facet(seen, m.surface, shadingNormal(m, h.ground, h.normal), v, 0.0, h.ratio,
          scratch.beams.hitLit.data() + h.litOffset);
    out.radiance += seen * Rgb(h.throughput);
  }
  for (BeamEscape& e : scratch.beams.escapes) e.dir = frame.vectorToWorld(e.dir);
  return out;
}

GrooveAov grooveAov(const GrooveSurface& surface, const GrooveSettings& settings,
                    const EffectPlan& plan, const SurfaceInteraction& si, GrooveScratch& scratch,
                    GrooveCounters& counters) {
  GrooveAov out;
  const TextureFrame frame(si);
  if (!frame.valid) return out;
  if (!evaluateFootprint(surface, settings, plan, viewQuery(si, frame), scratch, counters))
    return out;
  double best = 0;
  for (const FacetContribution& f : scratch.facets) {
    if (f.ground) continue;
    out.coverage += f.rView;
    if (f.rView > best) {  // ties keep the first facet: the kernel's order is deterministic
      best = f.rView;
      out.facet = int(f.key & 0xffffffff);  // key = (profile, mirrored) << 32 | facet
    }
  }
  double nearest = INFINITY;
  for (const FoundGroove& g : scratch.found)
    if (g.at.distance2 < nearest) {
      nearest = g.at.distance2;
      out.path = g.path;
    }
  return out;
}

}  // namespace furrow
