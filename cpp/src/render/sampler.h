// Pixel samples on a kx x ky grid of strata (kx ky = spp, as square as spp
// allows); spp = 1 is the pixel centre. Each sample's footprint is its
// stratum, so the footprints of a pixel tile it exactly: the groove kernel
// integrates each stratum analytically, and its samples sit at the strata
// centres. Methods that only point-sample (the geometry reference) jitter
// within the strata instead.
#pragma once
#include <cmath>

#include "core/rng.h"
#include "core/vec.h"

namespace furrow {

class PixelSampler {
 public:
  PixelSampler(int spp, bool jitter) : spp_(spp), jitter_(jitter) {
    kx_ = int(std::floor(std::sqrt(double(spp))));
    while (kx_ > 1 && spp % kx_ != 0) --kx_;
    ky_ = spp / kx_;
  }
  int count() const { return spp_; }
  // Offset in [0, 1)^2 within the pixel for sample i.
  Vec2d offset(int i, Rng& rng) const {
    const double jx = jitter_ && spp_ > 1 ? rng.uniform() : 0.5;
    const double jy = jitter_ && spp_ > 1 ? rng.uniform() : 0.5;
    return {(i % kx_ + jx) / kx_, (i / kx_ + jy) / ky_};
  }
  // Half-axes of a sample's footprint in pixels along x and y: its stratum.
  Vec2d footprintHalfAxes() const { return {0.5 / kx_, 0.5 / ky_}; }

 private:
  int spp_, kx_ = 1, ky_ = 1;
  bool jitter_;
};

}  // namespace furrow
