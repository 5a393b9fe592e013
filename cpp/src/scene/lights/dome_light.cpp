#include "scene/lights/dome_light.h"

#include <OpenImageIO/imagebuf.h>

#include <algorithm>
#include <stdexcept>

namespace furrow {
namespace {

// Storm's ProjectToLatLong and its inverse, in the light's frame.
Vec2d toLatLong(const Vec3d& d) {
  const double u = (std::atan2(d.z, d.x) + 0.5 * kPi) / (2 * kPi);
  return {u - std::floor(u), std::acos(std::clamp(d.y, -1.0, 1.0)) / kPi};
}
Vec3d fromLatLong(double u, double v) {
  const double theta = v * kPi, phi = 2 * kPi * u - 0.5 * kPi;
  return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

// Index of the interval of a CDF (n + 1 entries, cdf[0] = 0, cdf[n] = 1)
// holding u, and u's position in it.
int sampleCdf(const double* cdf, int n, double u, double& frac) {
  const int i = int(std::upper_bound(cdf, cdf + n + 1, u) - cdf) - 1;
  const int k = std::clamp(i, 0, n - 1);
  const double w = cdf[k + 1] - cdf[k];
  frac = w > 0 ? std::clamp((u - cdf[k]) / w, 0.0, 1.0) : 0.5;
  return k;
}

}  // namespace

Rgb DomeLight::radianceFrom(const Vec3d& worldDir) const {
  if (!textured()) return radiance;
  const Vec2d uv = toLatLong(normalize(toLocal.vector(worldDir)));
  const int x = std::min(width - 1, int(uv.x * width)), y = std::min(height - 1, int(uv.y * height));
  const float* t = &texels[(size_t(y) * size_t(width) + size_t(x)) * 3];
  return radiance * Rgb{t[0], t[1], t[2]};
}

bool DomeLight::sampleLi(const LightQuery& r, double u1, double u2, LiSample& s) const {
  s.distance = INFINITY;
  if (!textured()) {
    // Cosine-weighted about the normal: pdf cos / pi, so the estimate of the
    // irradiance before the cosine is L pi / cos.
    const double rr = std::sqrt(u1), phi = 2 * kPi * u2;
    const double z = std::sqrt(std::max(0.0, 1 - u1));
    if (!(z > 1e-6)) return false;
    Vec3d t, b;
    frameAround(r.n, t, b);
    s.wi = normalize(t * (rr * std::cos(phi)) + b * (rr * std::sin(phi)) + r.n * z);
    s.irradiance = radiance * float(kPi / z);
    s.pdf = z / kPi;
    return true;
  }
  double fy, fx;
  const int y = sampleCdf(rowCdf.data(), height, u1, fy);
  const double* row = &colCdf[size_t(y) * size_t(width + 1)];
  const int x = sampleCdf(row, width, u2, fx);
  const double u = (x + fx) / width, v = (y + fy) / height;
  const double sinTheta = std::sin(v * kPi);
  if (!(sinTheta > 0)) return false;
  // pdf over (u, v) of the piecewise-constant texel, then per solid angle:
  // dω = 2 pi^2 sin(theta) du dv.
  const double pdfUV = (rowCdf[size_t(y) + 1] - rowCdf[size_t(y)]) * height *
                       (row[x + 1] - row[x]) * width;
  if (!(pdfUV > 0)) return false;
  const double pdf = pdfUV / (2 * kPi * kPi * sinTheta);
  s.wi = normalize(toWorld.vector(fromLatLong(u, v)));
  const float* t = &texels[(size_t(y) * size_t(width) + size_t(x)) * 3];
  s.irradiance = radiance * Rgb{t[0], t[1], t[2]} * float(1.0 / pdf);
  s.pdf = pdf;
  return true;
}

LiHit DomeLight::hitLi(const LightQuery& r, const Vec3d& wi) const {
  LiHit h;
  h.radiance = radianceFrom(wi);
  if (!textured()) {
    h.pdf = std::max(0.0, dot(wi, r.n)) / kPi;
    return h;
  }
  const Vec2d uv = toLatLong(normalize(toLocal.vector(wi)));
  const int x = std::min(width - 1, int(uv.x * width)), y = std::min(height - 1, int(uv.y * height));
  const double sinTheta = std::sin(uv.y * kPi);
  if (!(sinTheta > 0)) return h;
  const double* row = &colCdf[size_t(y) * size_t(width + 1)];
  const double pdfUV = (rowCdf[size_t(y) + 1] - rowCdf[size_t(y)]) * height *
                       (row[x + 1] - row[x]) * width;
  h.pdf = pdfUV / (2 * kPi * kPi * sinTheta);
  return h;
}

void DomeLight::loadTexture(const std::string& path) {
  OIIO::ImageBuf buf(path);
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT))
    throw std::runtime_error(path + ": cannot read dome light texture: " + buf.geterror());
  const OIIO::ImageSpec& spec = buf.spec();
  width = spec.width;
  height = spec.height;
  texels.assign(size_t(width) * size_t(height) * 3, 0.0f);
  OIIO::ROI roi(0, width, 0, height, 0, 1, 0, std::min(3, spec.nchannels));
  buf.get_pixels(roi, OIIO::TypeDesc::FLOAT, texels.data(), 3 * sizeof(float));
  if (spec.nchannels < 3)  // grey: replicate the channel
    for (size_t i = 0; i < texels.size(); i += 3) texels[i + 1] = texels[i + 2] = texels[i];
  rowCdf.assign(size_t(height) + 1, 0.0);
  colCdf.assign(size_t(height) * size_t(width + 1), 0.0);
  for (int y = 0; y < height; ++y) {
    const double sinTheta = std::sin((y + 0.5) / height * kPi);
    double* row = &colCdf[size_t(y) * size_t(width + 1)];
    for (int x = 0; x < width; ++x) {
      const float* t = &texels[(size_t(y) * size_t(width) + size_t(x)) * 3];
      // A floor keeps every direction reachable (the estimator stays unbiased).
      const double lum = 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2];
      row[x + 1] = row[x] + (std::max(lum, 0.0) + 1e-6) * sinTheta;
    }
    rowCdf[size_t(y) + 1] = rowCdf[size_t(y)] + row[width];
    for (int x = 1; x <= width; ++x) row[x] /= row[width];
  }
  for (int y = 1; y <= height; ++y) rowCdf[size_t(y)] /= rowCdf[size_t(height)];
}

}  // namespace furrow
