// The pixel reconstruction filter (UsdRender-style furrow:pixelFilter,
// `furrow render --filter NAME[:WIDTH]`; docs/conventions.md). Separable:
// the 2-D weight of a screen offset (x, y) from the pixel centre is
// g(x / r) g(y / r) / r^2 with r = width / 2 pixels and g one of the 1-D
// profiles below on t in [-1, 1], each normalised to integrate to 1 so that
// a constant image stays constant. All are non-negative, so the renderer
// can draw samples from them (filter importance sampling: every sample
// weighs 1 / spp and images stay deterministic) and the groove kernel can
// use them as a measure over the footprint (grooves/filtered_measure.h).
#pragma once

namespace furrow {

enum class PixelFilterKind { Box, Tent, Gaussian, BlackmanHarris };

class PixelFilter {
 public:
  PixelFilter() = default;  // the unit box
  PixelFilter(PixelFilterKind kind, double width);

  PixelFilterKind kind = PixelFilterKind::Box;
  double radius = 0.5;  // pixels: half the width

  bool isUnitBox() const { return kind == PixelFilterKind::Box && radius == 0.5; }
  // The 1-D profile on t in [-1, 1] (0 outside): density, its exact
  // cumulative integral from -1 and that integral's inverse.
  double density(double t) const;
  double cdf(double t) const;
  double inverseCdf(double u) const;  // u in [0, 1] -> t in [-1, 1]

 private:
  // Gaussian: sigma over the radius (width / 4: truncated at +-2 sigma and
  // renormalised by erf(1 / (sigma sqrt 2)), kept here: the kernel
  // evaluates the profile per quadrature point).
  static constexpr double kSigma = 0.5;
  double gaussianMass_ = 1.0;
};

// The default width of each filter in pixels (docs/conventions.md).
double defaultFilterWidth(PixelFilterKind kind);

// "box", "tent", "gaussian", "blackman-harris" -> kind; false if unknown.
bool pixelFilterFromName(const char* name, PixelFilterKind& kind);

}  // namespace furrow
