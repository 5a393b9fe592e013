// Pixel samples on a kx x ky grid of strata (kx ky = spp, as square as spp
// allows) over the pixel filter's support (core/pixel_filter.h). Each axis
// is cut where the filter's 1-D cdf crosses j / k, so every stratum holds
// 1 / spp of the filter's mass and samples weigh alike (filter importance
// sampling, deterministic: no splatting across pixels). Each sample's
// footprint is its stratum, so the footprints of a pixel tile the support
// exactly: the groove kernel integrates each stratum analytically, and the
// samples sit at the strata centres. At spp = 1 the one footprint is the
// whole support and the kernel weighs it by the filter itself (footprint
// filter). Methods that only point-sample (the geometry reference) jitter
// within the strata instead, by the filter's inverse cdf. The unit box
// (width 1) keeps the plain grid: stratum (i, j) of [0, 1)^2.
#pragma once
#include <cmath>
#include <vector>

#include "core/pixel_filter.h"
#include "core/rng.h"
#include "core/vec.h"

namespace furrow {

class PixelSampler {
 public:
  PixelSampler(int spp, bool jitter, const PixelFilter& filter = {})
      : spp_(spp), jitter_(jitter), filter_(filter) {
    kx_ = int(std::floor(std::sqrt(double(spp))));
    while (kx_ > 1 && spp % kx_ != 0) --kx_;
    ky_ = spp / kx_;
    cutsX_ = cuts(kx_);
    cutsY_ = cuts(ky_);
  }
  int count() const { return spp_; }
  // Offset in pixels from the pixel's corner for sample i: in [0, 1)^2 for
  // the unit box, else within the filter's support around the centre.
  Vec2d offset(int i, Rng& rng) const {
    const double jx = jitter_ && spp_ > 1 ? rng.uniform() : 0.5;
    const double jy = jitter_ && spp_ > 1 ? rng.uniform() : 0.5;
    const int ix = i % kx_, iy = i / kx_;
    if (filter_.isUnitBox()) return {(ix + jx) / kx_, (iy + jy) / ky_};
    return {0.5 + filter_.radius * at(cutsX_, ix, kx_, jx),
            0.5 + filter_.radius * at(cutsY_, iy, ky_, jy)};
  }
  // Half-axes of sample i's footprint in pixels along x and y: its stratum.
  Vec2d footprintHalfAxes(int i) const {
    if (filter_.isUnitBox()) return {0.5 / kx_, 0.5 / ky_};
    const int ix = i % kx_, iy = i / kx_;
    return {0.5 * filter_.radius * (cutsX_[size_t(ix) + 1] - cutsX_[size_t(ix)]),
            0.5 * filter_.radius * (cutsY_[size_t(iy) + 1] - cutsY_[size_t(iy)])};
  }
  // The filter the kernel weighs a sample's footprint by: the pixel filter
  // when the footprint is its whole support (spp 1), null (uniform) for a
  // stratum or the box.
  const PixelFilter* footprintFilter() const {
    return spp_ == 1 && filter_.kind != PixelFilterKind::Box ? &filter_ : nullptr;
  }

 private:
  // The k + 1 stratum boundaries along an axis, normalised to [-1, 1].
  std::vector<double> cuts(int k) const {
    std::vector<double> c(size_t(k) + 1);
    for (int j = 0; j <= k; ++j) c[size_t(j)] = filter_.inverseCdf(double(j) / k);
    return c;
  }
  // A point of stratum j: the midpoint of its boundaries, or where the cdf
  // reaches (j + u) / k when jittered (u in [0, 1)).
  double at(const std::vector<double>& c, int j, int k, double u) const {
    if (!jitter_ || spp_ == 1) return 0.5 * (c[size_t(j)] + c[size_t(j) + 1]);
    return filter_.inverseCdf((j + u) / k);
  }

  int spp_, kx_ = 1, ky_ = 1;
  bool jitter_;
  PixelFilter filter_;
  std::vector<double> cutsX_, cutsY_;
};

}  // namespace furrow
