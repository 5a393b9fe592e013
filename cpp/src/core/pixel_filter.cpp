#include "core/pixel_filter.h"

#include <cmath>
#include <cstring>

namespace furrow {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The 4-term Blackman-Harris window centred on 0 over [-1, 1]:
// a0 + a1 cos(pi t) + a2 cos(2 pi t) + a3 cos(3 pi t) (Harris 1978, its
// "minimum 4-term" coefficients with the alternating signs absorbed by the
// shift to the centre). Its integral over [-1, 1] is 2 a0.
constexpr double kBh[4] = {0.35875, 0.48829, 0.14128, 0.01168};

// cos(k pi t) and sin(k pi t) for k = 1, 2, 3 from one cos and one sin
// (the multiple-angle identities).
struct Harmonics {
  double c[4], s[4];
  explicit Harmonics(double t) {
    c[1] = std::cos(kPi * t);
    s[1] = std::sin(kPi * t);
    c[2] = 2 * c[1] * c[1] - 1;
    s[2] = 2 * s[1] * c[1];
    c[3] = c[1] * (2 * c[2] - 1);
    s[3] = s[1] * (2 * c[2] + 1);
  }
};

}  // namespace

PixelFilter::PixelFilter(PixelFilterKind k, double width) : kind(k), radius(0.5 * width) {
  // The mass of a unit Gaussian inside the truncation.
  gaussianMass_ = std::erf(1.0 / (kSigma * std::sqrt(2.0)));
}

double PixelFilter::density(double t) const {
  if (!(t >= -1.0 && t <= 1.0)) return 0.0;
  switch (kind) {
    case PixelFilterKind::Box:
      return 0.5;
    case PixelFilterKind::Tent:
      return 1.0 - std::abs(t);
    case PixelFilterKind::Gaussian:
      return std::exp(-0.5 * t * t / (kSigma * kSigma)) /
             (kSigma * std::sqrt(2.0 * kPi) * gaussianMass_);
    case PixelFilterKind::BlackmanHarris: {
      const Harmonics h(t);
      return (kBh[0] + kBh[1] * h.c[1] + kBh[2] * h.c[2] + kBh[3] * h.c[3]) / (2.0 * kBh[0]);
    }
  }
  return 0.0;
}

double PixelFilter::cdf(double t) const {
  if (!(t > -1.0)) return 0.0;
  if (!(t < 1.0)) return 1.0;
  switch (kind) {
    case PixelFilterKind::Box:
      return 0.5 * (t + 1.0);
    case PixelFilterKind::Tent:
      return t < 0 ? 0.5 * (1.0 + t) * (1.0 + t) : 1.0 - 0.5 * (1.0 - t) * (1.0 - t);
    case PixelFilterKind::Gaussian:
      return 0.5 + 0.5 * std::erf(t / (kSigma * std::sqrt(2.0))) / gaussianMass_;
    case PixelFilterKind::BlackmanHarris: {
      const Harmonics h(t);
      return 0.5 * (t + 1.0) +
             (kBh[1] * h.s[1] / kPi + kBh[2] * h.s[2] / (2 * kPi) + kBh[3] * h.s[3] / (3 * kPi)) /
                 (2.0 * kBh[0]);
    }
  }
  return 0.0;
}

double PixelFilter::inverseCdf(double u) const {
  if (!(u > 0.0)) return -1.0;
  if (!(u < 1.0)) return 1.0;
  switch (kind) {
    case PixelFilterKind::Box:
      return 2.0 * u - 1.0;
    case PixelFilterKind::Tent:
      return u < 0.5 ? std::sqrt(2.0 * u) - 1.0 : 1.0 - std::sqrt(2.0 * (1.0 - u));
    default:
      break;
  }
  // Smooth monotone profiles: bisection on the exact cdf, 60 halvings of
  // [-1, 1] reach the double spacing (deterministic, no tolerance test).
  double lo = -1.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double defaultFilterWidth(PixelFilterKind kind) {
  switch (kind) {
    case PixelFilterKind::Box: return 1.0;
    case PixelFilterKind::Tent: return 2.0;
    case PixelFilterKind::Gaussian: return 2.0;
    case PixelFilterKind::BlackmanHarris: return 3.0;
  }
  return 1.0;
}

bool pixelFilterFromName(const char* name, PixelFilterKind& kind) {
  static const struct { const char* name; PixelFilterKind kind; } kNames[] = {
      {"box", PixelFilterKind::Box},
      {"tent", PixelFilterKind::Tent},
      {"gaussian", PixelFilterKind::Gaussian},
      {"blackman-harris", PixelFilterKind::BlackmanHarris}};
  for (const auto& n : kNames)
    if (std::strcmp(name, n.name) == 0) {
      kind = n.kind;
      return true;
    }
  return false;
}

}  // namespace furrow
