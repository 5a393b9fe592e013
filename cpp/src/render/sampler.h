// Pixel sample positions: spp = 1 is the pixel centre; a square spp is a
// jittered k x k grid; any other spp uses N-rooks (stratified in x and y).
#pragma once
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/rng.h"
#include "core/vec.h"

namespace furrow {

class PixelSampler {
 public:
  explicit PixelSampler(int spp) : spp_(spp), k_(int(std::lround(std::sqrt(double(spp))))) {
    if (k_ * k_ != spp_) k_ = 0;
    // y stratum of sample i is (i * step_) mod spp: a permutation (rank-1
    // lattice) when step_ is coprime with spp.
    step_ = std::max(1, int(std::ceil(std::sqrt(double(spp_)))));
    while (std::gcd(step_, spp_) != 1) ++step_;
  }
  int count() const { return spp_; }
  // Offset in [0, 1)^2 within the pixel for sample i.
  Vec2d offset(int i, Rng& rng) const {
    if (spp_ == 1) return {0.5, 0.5};
    if (k_ > 0) return {(i % k_ + rng.uniform()) / k_, (i / k_ + rng.uniform()) / k_};
    const int y = int((long(i) * step_) % spp_);
    return {(i + rng.uniform()) / spp_, (y + rng.uniform()) / spp_};
  }
  // Half-axis of a sample's footprint in pixels: the whole pixel for one
  // sample, a 1/sqrt(spp) share of it otherwise (as pbrt scales differentials).
  double footprintHalfWidth() const { return 0.5 / std::sqrt(double(spp_)); }

 private:
  int spp_, k_, step_ = 1;
};

}  // namespace furrow
