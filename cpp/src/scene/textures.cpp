#include "scene/textures.h"

#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>

namespace furrow {
namespace {

float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

}  // namespace

struct TextureCache::Impl {
  OIIO::TextureSystem* ts = nullptr;
  std::vector<OIIO::TextureSystem::TextureHandle*> handles;
  Impl() : ts(OIIO::TextureSystem::create(false)) {
    // Files without mip-maps are mip-mapped on load ("automip"): the
    // footprint filter needs the pyramid.
    ts->attribute("automip", 1);
    ts->attribute("max_memory_MB", 1024.0f);
  }
  ~Impl() { OIIO::TextureSystem::destroy(ts); }
};

TextureCache::TextureCache() : impl_(std::make_unique<Impl>()) {}
TextureCache::~TextureCache() = default;

int TextureCache::add(const std::string& path) {
  const auto it = std::find(files_.begin(), files_.end(), path);
  if (it != files_.end()) return int(it - files_.begin());
  files_.push_back(path);
  impl_->handles.push_back(impl_->ts->get_texture_handle(OIIO::ustring(path)));
  return int(files_.size()) - 1;
}

void evaluateInput(const TextureCache* cache, const TextureInput& in, const TextureLookup& at,
                   float* out) {
  if (in.source != InputSource::DisplayColor && cache) return cache->evaluate(in, at, out);
  float v[4] = {in.fallback[0], in.fallback[1], in.fallback[2], in.fallback[3]};
  if (in.source == InputSource::DisplayColor && at.hasDisplayColor) {
    v[0] = at.displayColor.x;
    v[1] = at.displayColor.y;
    v[2] = at.displayColor.z;
  }
  for (int c = 0; c < in.channels; ++c) out[c] = v[c];
}

void TextureCache::evaluate(const TextureInput& in, const TextureLookup& at, float* out) const {
  float v[4] = {in.fallback[0], in.fallback[1], in.fallback[2], in.fallback[3]};
  const double* m = in.xf;
  auto apply = [m](const Vec2d& p) { return Vec2d{m[0] * p.x + m[1] * p.y, m[2] * p.x + m[3] * p.y}; };
  const Vec2d st = apply(at.st) + Vec2d{m[4], m[5]};
  const Vec2d dx = apply(at.dstdx), dy = apply(at.dstdy);
  OIIO::TextureOpt opt;
  opt.firstchannel = in.firstChannel;
  opt.swrap = OIIO::TextureOpt::Wrap(in.wrapS);
  opt.twrap = OIIO::TextureOpt::Wrap(in.wrapT);
  opt.fill = in.fallback[in.firstChannel];
  opt.missingcolor = in.fallback;
  float texel[4] = {0, 0, 0, 0};
  // USD's t runs up the image, OpenImageIO's down from the top row.
  OIIO::TextureSystem* ts = impl_->ts;
  const bool ok = ts->texture(impl_->handles[size_t(in.texture)], ts->get_perthread_info(), opt,
                              float(st.x), float(1.0 - st.y), float(dx.x), float(-dx.y),
                              float(dy.x), float(-dy.y), in.channels, texel);
  if (!ok) ts->geterror();  // a missing file was warned about; the fallback stands
  for (int c = 0; c < in.channels; ++c) {
    float t = ok ? texel[c] : in.fallback[in.firstChannel + c];
    if (ok && in.srgb && in.firstChannel + c < 3) t = srgbToLinear(t);
    out[c] = ok ? t * in.scale[in.firstChannel + c] + in.bias[in.firstChannel + c] : t;
  }
}

size_t TextureCache::memoryBytes() const {
  long long bytes = 0;
  impl_->ts->getattribute("stat:cache_memory_used", OIIO::TypeDesc::INT64, &bytes);
  return size_t(std::max(0LL, bytes));
}

}  // namespace furrow
