#include "grooves/filtered_measure.h"

#include <algorithm>
#include <cmath>

namespace furrow {
namespace {

// Gauss-Legendre rules on [-1, 1] (the roots of P_n and their weights),
// the non-negative half of each symmetric rule: n = 2, 12, 16.
constexpr double kX2[1] = {0.5773502691896257};
constexpr double kW2[1] = {1.0};
constexpr double kX12[6] = {
    0.1252334085114689, 0.3678314989981802, 0.5873179542866175, 0.7699026741943047,
    0.9041172563704748, 0.9815606342467192};
constexpr double kW12[6] = {
    0.2491470458134027, 0.2334925365383546, 0.20316742672306573, 0.16007832854334642,
    0.10693932599531907, 0.04717533638651141};
constexpr double kX16[8] = {
    0.09501250983763744, 0.2816035507792589, 0.45801677765722737, 0.6178762444026438,
    0.755404408355003, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
constexpr double kW16[8] = {
    0.18945061045506864, 0.18260341504492364, 0.16915651939500265, 0.1495959888165767,
    0.12462897125553407, 0.0951585116824926, 0.062253523938647456, 0.027152459411754176};

struct Rule {
  const double* x;
  const double* w;
  int half;
};

// Box and tent: pieces of degree <= 3, exact with 2 points. Gaussian
// (width / 4 sigma) and Blackman-Harris: the fewest points whose error
// against brute force is below 2e-12 (tests/kernel/test_filtered_measure.py).
Rule ruleFor(PixelFilterKind kind) {
  switch (kind) {
    case PixelFilterKind::Gaussian: return {kX12, kW12, 6};
    case PixelFilterKind::BlackmanHarris: return {kX16, kW16, 8};
    default: return {kX2, kW2, 1};
  }
}

}  // namespace

double projectedFilterCdf(const PixelFilter& f, double a, double b, double s) {
  a = std::abs(a);
  b = std::abs(b);
  if (a > b) std::swap(a, b);
  if (!(b > 0)) return s >= 0 ? 1.0 : 0.0;  // a point footprint
  if (!(s > -(a + b))) return 0.0;
  if (!(s < a + b)) return 1.0;
  // Narrower than rounding can see: aX + bY = bY to O((a / b)^2).
  if (!(a > 1e-9 * b)) return f.cdf(s / b);
  const Rule rule = ruleFor(f.kind);
  double cuts[6];
  int nc = 0;
  cuts[nc++] = -1.0;
  cuts[nc++] = 1.0;
  const auto cut = [&](double x) {
    if (x > -1.0 && x < 1.0) cuts[nc++] = x;
  };
  cut((s - b) / a);
  cut((s + b) / a);
  if (f.kind == PixelFilterKind::Tent) {
    cut(0.0);
    cut(s / a);
  }
  std::sort(cuts, cuts + nc);
  double sum = 0.0;
  for (int i = 0; i + 1 < nc; ++i) {
    const double x0 = cuts[i], x1 = cuts[i + 1];
    if (!(x1 > x0)) continue;
    const double zMid = (s - a * 0.5 * (x0 + x1)) / b;
    if (zMid >= 1.0) {  // G = 1 on the whole piece
      sum += f.cdf(x1) - f.cdf(x0);
      continue;
    }
    if (zMid <= -1.0) continue;  // G = 0
    const double c = 0.5 * (x0 + x1), h = 0.5 * (x1 - x0);
    double piece = 0.0;
    for (int k = 0; k < rule.half; ++k)
      for (const double x : {c - h * rule.x[k], c + h * rule.x[k]})
        piece += rule.w[k] * f.density(x) * f.cdf((s - a * x) / b);
    sum += piece * h;
  }
  return std::clamp(sum, 0.0, 1.0);
}

}  // namespace furrow
