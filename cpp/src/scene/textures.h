// UsdPreviewSurface inputs connected to UsdUVTexture or UsdPrimvarReader
// shaders, evaluated per hit. Textures go through OpenImageIO's
// TextureSystem (mip-mapped, filtered by the ray-differential footprint);
// the Python material adapter resolves the network (UsdTransform2d, the
// primvar reader's varname, wrap modes, scale/bias, colour space, fallback).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/vec.h"
#include "scene/preview_surface.h"

namespace furrow {

enum class InputSource : int { Texture = 0, DisplayColor = 1 };

// One connected input: value = texel[channel...] * scale + bias.
struct TextureInput {
  InputSource source = InputSource::Texture;
  int texture = -1;          // index into TextureCache files
  int firstChannel = 0;      // output r=0, g=1, b=2, a=3; rgb starts at 0
  int channels = 3;          // 1 or 3
  float scale[4] = {1, 1, 1, 1}, bias[4] = {0, 0, 0, 0};
  float fallback[4] = {0, 0, 0, 1};
  int wrapS = 3, wrapT = 3;  // OIIO::TextureOpt::Wrap (3 = periodic, USD's "repeat")
  bool srgb = false;         // sourceColorSpace sRGB (or auto on 8-bit files)
  // UsdTransform2d: st' = (a b; c d) st + (e f).
  double xf[6] = {1, 0, 0, 1, 0, 0};
};

// The inputs of one material that are connected (an index per input, -1 =
// the constant in PreviewSurface).
struct MaterialInputs {
  int diffuseColor = -1, emissiveColor = -1, specularColor = -1, roughness = -1,
      metallic = -1, opacity = -1, normal = -1;
  float opacityThreshold = 0;  // > 0: opacity below it cuts the surface out
  bool any() const {
    return diffuseColor >= 0 || emissiveColor >= 0 || specularColor >= 0 || roughness >= 0 ||
           metallic >= 0 || opacity >= 0 || normal >= 0;
  }
};

// Where an input is looked up: the texture coordinates and their footprint
// (full pixel derivatives) and the mesh's displayColor at the hit.
struct TextureLookup {
  Vec2d st, dstdx, dstdy;
  Rgb displayColor;
  bool hasDisplayColor = false;
};

// Owns OpenImageIO's TextureSystem (one per scene, shared by all threads).
class TextureCache {
 public:
  TextureCache();
  ~TextureCache();
  TextureCache(const TextureCache&) = delete;
  TextureCache& operator=(const TextureCache&) = delete;
  int add(const std::string& path);  // the file's index (each file once)
  // Writes input.channels values of a texture input at the lookup into
  // out (primvar readers: evaluateInput, which needs no cache).
  void evaluate(const TextureInput& input, const TextureLookup& at, float* out) const;
  size_t memoryBytes() const;   // the cache's resident texels
  size_t fileCount() const { return files_.size(); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> files_;
};

// A material input at a hit: a primvar reader's (displayColor, no cache
// needed) or a texture's through the cache; the fallback where neither.
void evaluateInput(const TextureCache* cache, const TextureInput& in, const TextureLookup& at,
                   float* out);

}  // namespace furrow
