#include "render/grooved_shading.h"

#include <algorithm>

#include "render/direct_lighting.h"

namespace furrow {
namespace {

// Texture space (U, V, W) maps to world by M = [dP/du, dP/dv, s W]: a groove
// height w (UV units) is the world height w * s (docs/conventions.md).
// Directions go to texture space by M^-1, normals back by M^-T.
struct TextureFrame {
  double inv[3][3];  // M^-1
  bool valid = false;

  explicit TextureFrame(const SurfaceInteraction& si) {
    const Vec3d c0 = si.dpdu, c1 = si.dpdv, c2 = si.ns * si.uvToWorldScale();
    const Vec3d r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
    const double det = dot(c0, r0);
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
  Vec3d toTexture(const Vec3d& w) const {
    return normalize(Vec3d{inv[0][0] * w.x + inv[0][1] * w.y + inv[0][2] * w.z,
                           inv[1][0] * w.x + inv[1][1] * w.y + inv[1][2] * w.z,
                           inv[2][0] * w.x + inv[2][1] * w.y + inv[2][2] * w.z});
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

Rgb shadeGrooved(const Scene& scene, const GrooveSurface& surface, const EffectPlan& plan,
                 const SurfaceInteraction& si, const LightSample* lights, int n,
                 GrooveScratch& scratch, GrooveCounters& counters) {
  const TextureFrame frame(si);
  const PreviewSurface& base = scene.material(surface.surfaceMaterial);
  if (!frame.valid) return shadePlain(base, si, lights, n);
  Vec3d L[kMaxKernelLights];
  const int nl = std::min(n, kMaxKernelLights);
  for (int k = 0; k < nl; ++k) L[k] = frame.toTexture(lights[k].wi);
  GrooveQuery q = viewQuery(si, frame);
  q.L = L;
  q.lightCount = nl;
  if (!evaluateFootprint(surface, scene.grooveSettings, plan, q, scratch, counters))
    return shadePlain(base, si, lights, n);

  Rgb radiance;
  for (const FacetContribution& f : scratch.facets) {
    const PreviewSurface& m = scene.material(f.material);
    const Vec3d N = f.ground ? si.ns : frame.normalToWorld(f.normal);
    radiance += m.emissiveColor * float(f.rView);
    for (int k = 0; k < nl; ++k) {
      const double r = scratch.rLit[size_t(f.litOffset + k)];
      if (!(r > 0)) continue;
      const BrdfTerms b = evalPreviewSurface(m, N, si.wo, lights[k].wi);
      radiance += (b.diffuse * lights[k].diffuse + b.specular * lights[k].specular) *
                  lights[k].irradiance * float(r);
    }
  }
  return radiance;
}

GrooveAov grooveAov(const Scene& scene, const GrooveSurface& surface, const EffectPlan& plan,
                    const SurfaceInteraction& si, GrooveScratch& scratch,
                    GrooveCounters& counters) {
  GrooveAov out;
  const TextureFrame frame(si);
  if (!frame.valid) return out;
  if (!evaluateFootprint(surface, scene.grooveSettings, plan, viewQuery(si, frame), scratch,
                         counters))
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
