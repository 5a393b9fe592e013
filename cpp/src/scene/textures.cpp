#include "scene/textures.h"

#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>

namespace furrow {
namespace {

float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// Footprint assembly (Schilling, Knittel and Strasser, "Texram: a smart
// memory for texturing", IEEE CG&A 1996): the box filter over the
// footprint parallelogram (derivatives dx, dy) is the mean of its strata
// along the longer side, each no longer than the shorter side and looked up
// with its own pixel-to-pixel derivatives (OpenImageIO's convention).
// OpenImageIO's anisotropic filter alone is wider than the box along the
// major axis (Gaussian weights over +-1 derivative, texturesys.cpp
// compute_ellipse_sampling) and narrower up to aspect 1.5 (one probe sized
// by the minor axis): a grazing checker is 2.8% from its supersampled
// reference with one lookup, 1.8% assembled (tests/scenes/test_textures.py).
// Beyond kMaxStrata a stratum is itself anisotropic and OpenImageIO filters
// it (its own anisotropy limit is 32).
constexpr int kMaxStrata = 16;

int strataOf(const Vec2d& longer, const Vec2d& shorter) {
  const double l = length(longer), s = length(shorter);
  if (!(l > s)) return 1;
  return s > 0 ? int(std::min(double(kMaxStrata), std::ceil(l / s))) : kMaxStrata;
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
  const bool xLonger = length(dx) >= length(dy);
  const Vec2d longer = xLonger ? dx : dy, shorter = xLonger ? dy : dx;
  const int n = strataOf(longer, shorter);
  const Vec2d step = longer * (1.0 / n);
  float texel[4] = {0, 0, 0, 0};
  OIIO::TextureSystem* ts = impl_->ts;
  OIIO::TextureSystem::Perthread* thread = ts->get_perthread_info();
  bool ok = true;
  for (int i = 0; i < n && ok; ++i) {
    const Vec2d p = st + step * (i + 0.5 - 0.5 * n);  // the stratum's centre
    float sample[4] = {0, 0, 0, 0};
    // USD's t runs up the image, OpenImageIO's down from the top row.
    ok = ts->texture(impl_->handles[size_t(in.texture)], thread, opt, float(p.x),
                     float(1.0 - p.y), float(step.x), float(-step.y), float(shorter.x),
                     float(-shorter.y), in.channels, sample);
    for (int c = 0; c < in.channels; ++c) texel[c] += sample[c] / float(n);
  }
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
