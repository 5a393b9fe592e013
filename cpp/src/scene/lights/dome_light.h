// UsdLuxDomeLight: radiance from every direction, uniform or from a
// lat-long texture mapped as Storm maps it (ProjectToLatLong: +Y the zenith
// at the top row, longitude 0 towards +Z, +X at a quarter turn), in the
// light's frame. Uniform domes are sampled cosine-weighted about the
// shading normal; textured domes by their luminance x sin(theta)
// (pbrt-v4's ImageInfiniteLight: a piecewise-constant 2D distribution).
#pragma once
#include <string>
#include <vector>

#include "scene/lights/light_sample.h"

namespace furrow {

struct DomeLight {
  Xform toWorld, toLocal;  // rotation part used
  Rgb radiance;            // scales the texture (or is the uniform radiance)
  float diffuse = 1, specular = 1;
  bool visible = true;     // seen by camera rays (the background)
  // Texture: width x height RGB, linear; the marginal (rows) and
  // conditional (per row) CDFs of luminance x sin(theta).
  int width = 0, height = 0;
  std::vector<float> texels;
  std::vector<double> rowCdf, colCdf;  // height + 1, height * (width + 1)

  bool textured() const { return width > 0; }
  // Radiance arriving from direction worldDir (what a ray along it sees).
  Rgb radianceFrom(const Vec3d& worldDir) const;
  bool sampleLi(const LightQuery& r, double u1, double u2, LiSample& s) const;
  LiHit hitLi(const LightQuery& r, const Vec3d& wi) const;  // every direction meets the dome
  // Reads a lat-long image with OpenImageIO and builds the distribution;
  // throws std::runtime_error naming the file when it cannot be read.
  void loadTexture(const std::string& path);
};

}  // namespace furrow
