#include "render/material_eval.h"

namespace furrow {
namespace {

TextureLookup lookupAt(const SurfaceInteraction& si) {
  TextureLookup at;
  at.st = si.uv;
  // OpenImageIO's derivatives are pixel-to-pixel: the footprint's full
  // axes, twice its half-axes (the cache assembles them from strata).
  at.dstdx = si.duvdx * 2.0;
  at.dstdy = si.duvdy * 2.0;
  at.displayColor = si.displayColor;
  at.hasDisplayColor = si.hasDisplayColor;
  return at;
}

const MaterialInputs* inputsOf(const Scene& scene, int material) {
  if (material < 0 || material >= int(scene.materialInputs.size())) return nullptr;
  const MaterialInputs& in = scene.materialInputs[size_t(material)];
  return in.any() ? &in : nullptr;
}

float scalar(const Scene& scene, int input, const TextureLookup& at) {
  float v[3];
  evaluateInput(scene.textures.get(), scene.textureInputs[size_t(input)], at, v);
  return v[0];
}

Rgb color(const Scene& scene, int input, const TextureLookup& at) {
  const TextureInput& in = scene.textureInputs[size_t(input)];
  float v[3];
  evaluateInput(scene.textures.get(), in, at, v);
  return in.channels == 1 ? Rgb{v[0], v[0], v[0]} : Rgb{v[0], v[1], v[2]};
}

}  // namespace

MaterialSample sampleMaterial(const Scene& scene, int material, const SurfaceInteraction& si) {
  MaterialSample out;
  PreviewSurface& m = out.surface;
  m = scene.material(material);
  // With an opacityThreshold what is not cut out is opaque (hdPrman's
  // opacityAdjusted): opacity < 1 means transmission only without one.
  const bool cutOut = scene.hasCutOut(material);
  if (cutOut) m.opacity = 1;
  const MaterialInputs* in = inputsOf(scene, material);
  if (!in) return out;
  const TextureLookup at = lookupAt(si);
  if (in->diffuseColor >= 0) m.diffuseColor = color(scene, in->diffuseColor, at);
  if (in->emissiveColor >= 0) m.emissiveColor = color(scene, in->emissiveColor, at);
  if (in->specularColor >= 0) m.specularColor = color(scene, in->specularColor, at);
  if (in->roughness >= 0) m.roughness = scalar(scene, in->roughness, at);
  if (in->metallic >= 0) m.metallic = scalar(scene, in->metallic, at);
  if (in->opacity >= 0 && !cutOut) m.opacity = scalar(scene, in->opacity, at);
  if (in->normal >= 0 && si.hasUV) {
    const Rgb t = color(scene, in->normal, at);
    out.tangentNormal = Vec3d{double(t.x), double(t.y), double(t.z)};
    out.bends = true;
  }
  return out;
}

Vec3d bentNormal(const Vec3d& tangentNormal, const Vec3d& n, const Vec3d& ng, const Vec3d& dpdu,
                 const Vec3d& dpdv) {
  const Vec3d tu = normalize(dpdu - n * dot(n, dpdu));
  const Vec3d tv = normalize(cross(n, tu)) * (dot(cross(n, tu), dpdv) < 0 ? -1.0 : 1.0);
  const Vec3d bent =
      normalize(tu * tangentNormal.x + tv * tangentNormal.y + n * tangentNormal.z);
  return dot(bent, bent) > 0 && dot(bent, ng) >= 0 ? bent : n;
}

PreviewSurface evaluateMaterial(const Scene& scene, int material, SurfaceInteraction& si) {
  const MaterialSample m = sampleMaterial(scene, material, si);
  if (m.bends) si.ns = bentNormal(m.tangentNormal, si.ns, si.ng, si.dpdu, si.dpdv);
  return m.surface;
}

}  // namespace furrow
