// Paper section 6.1 on a unified cross-section (specular_beams.h).
//
// The paper re-runs the whole algorithm for each reflected footprint with
// E = -Er, inverting the masking order when Er comes from under the surface
// and keeping only the facets on the visible side of the same groove. On a
// cross-section the same question has an exact answer that needs neither
// rule: every ray of a beam is parallel, so along the coordinate across the
// beam (perp) the first facet a ray meets after leaving its source changes
// only where a projected facet end falls. Between two such breakpoints one
// facet is hit (or none: the sub-beam leaves the surface, 6.2), and because
// the rays are parallel the source part maps affinely onto the hit part. So
// a beam is split into sub-beams at the breakpoints and each one recurses
// with depth - 1, carrying the affine map back to the primary footprint,
// which weighs it exactly as facetRatios weighs the direct ratios. Rays
// from below the surface (transmission) follow the same rule.
#include "grooves/specular_beams.h"

#include <algorithm>
#include <cmath>

#include "grooves/glossy_lobe.h"

namespace furrow {
namespace {

// Sub-beams smaller than this share of the footprint are dropped (counted):
// each carries at most this much energy, and a V groove at grazing light
// would otherwise split without bound.
constexpr double kMinBeamMeasure = 1e-9;
// A footprint follows at most this many beams (counted beyond): the
// branching of deep chains over many facets is exponential in depth.
constexpr size_t kMaxBeamsPerFootprint = 1 << 14;

struct Frame {  // the coordinates across and along a beam in the (b, w) plane
  Vec2d n;
  double perp(const Vec2d& p) const { return n.x * p.y - n.y * p.x; }
  double along(const Vec2d& p) const { return n.x * p.x + n.y * p.y; }
};

Vec2d pointOn(const UnifiedSection& sec, int facet, double u) {
  const Vec2d a = sec.points[size_t(facet)], b = sec.points[size_t(facet) + 1];
  return a + (b - a) * u;
}

// The pieces of a beam (facet i, parameters [u0, u1], 2-D direction n) by
// the first thing each ray meets: facet j, -2 for the flat ground beyond
// the section, -1 for nothing (the ray leaves the surface).
void splitBeam(const UnifiedSection& sec, double top, double bottom, const Frame& f, int i,
               double p0, double p1, double u0, double u1, BeamWork& w) {
  const int nf = sec.facetCount();
  const double lo = std::min(p0, p1), hi = std::max(p0, p1);
  w.breaks.clear();
  w.breaks.push_back(lo);
  w.breaks.push_back(hi);
  for (int k = 0; k <= nf; ++k)
    if (w.perp[size_t(k)] > lo && w.perp[size_t(k)] < hi) w.breaks.push_back(w.perp[size_t(k)]);
  std::sort(w.breaks.begin(), w.breaks.end());
  const Vec2d first = sec.points.front(), last = sec.points.back();
  const double span = std::max(last.x - first.x, 1e-300);
  w.pieces.clear();
  for (size_t k = 0; k + 1 < w.breaks.size(); ++k) {
    const double xa = w.breaks[k], xb = w.breaks[k + 1];
    if (!(xb > xa)) continue;
    const double xm = 0.5 * (xa + xb);
    const Vec2d src = pointOn(sec, i, u0 + (xm - p0) / (p1 - p0) * (u1 - u0));
    const double a0 = f.along(src);
    // A hit must lie ahead by more than rounding: the source's neighbours
    // share its end points.
    const double eps = 1e-9 * (span + std::abs(a0));
    double best = INFINITY;
    int hit = -1;
    for (int j = 0; j < nf; ++j) {
      if (j == i) continue;
      const double pa = w.perp[size_t(j)], pb = w.perp[size_t(j) + 1];
      if (!(std::min(pa, pb) < xm && xm < std::max(pa, pb))) continue;
      const double a = f.along(pointOn(sec, j, (xm - pa) / (pb - pa)));
      if (a > a0 + eps && a < best) {
        best = a;
        hit = j;
      }
    }
    // The base surface goes on as flat ground (w = 0) past the section.
    if (f.n.y != 0.0) {
      const double s = -src.y / f.n.y;
      const double b = src.x + s * f.n.x;
      if (s > eps && (b < first.x || b > last.x) && a0 + s < best) {
        hit = -2;
        w.reachNeeded = std::max(w.reachNeeded, std::abs(b));
      }
    }
    // Leaving the section's range inside the layer [bottom, top] where the
    // surface lies (below the highest peak, or within the solid above the
    // deepest groove): a groove out there may be in the way.
    if (hit == -1 && (f.n.y > 0 ? src.y < top : src.y > bottom)) {
      const double b = f.n.y != 0.0 ? src.x + ((f.n.y > 0 ? top : bottom) - src.y) / f.n.y * f.n.x
                                    : INFINITY;
      if (!(b >= first.x && b <= last.x)) w.reachNeeded = std::max(w.reachNeeded, std::abs(b));
    }
    if (!w.pieces.empty() && w.pieces.back().facet == hit && w.pieces.back().x1 == xa)
      w.pieces.back().x1 = xb;
    else
      w.pieces.push_back({xa, xb, hit});
  }
}

// The lit measure of the hit part [va, vb] of facet j (parameter v, primary
// position X = ka v + kb, measure `whole`) under each light; appended to
// out.hitLit. A lit part is never more than the whole: capped, as both
// round differently at huge coordinates (docs/numerics.md).
void litMeasures(const SectionOptics& so, int j, double va, double vb, double ka, double kb,
                 double whole, BeamOutputs& out) {
  const int nf = so.section->facetCount();
  const double lo = std::min(va, vb), hi = std::max(va, vb);
  for (int k = 0; k < so.lightCount; ++k) {
    double m = 0;
    if (so.L[k].z > 0) {
      const FacetInterval& l = so.lit[size_t(k) * size_t(nf) + size_t(j)];
      const double c0 = std::max(lo, l.u0), c1 = std::min(hi, l.u1);
      if (c1 > c0) m = std::min(whole, footprintMeasure(so, ka * c0 + kb, ka * c1 + kb));
    }
    out.hitLit.push_back(m);
  }
}

// 6.2: where the rays of the part [ua, ub] of `facet` leaving along dir
// (texture space) cross the base plane w = 0, and how wide that strip is.
// Only the rays of primary positions inside S count (x = alpha u + beta
// clipped to [s0, s1], as footprintMeasure weighs them); the strip's ends
// are the part's ends carried along dir to w = 0 (a ray along the plane
// keeps its b).
void escapeSpan(const SectionOptics& so, int facet, double ua, double ub, double alpha,
                double beta, const Vec3d& dir, BeamEscape& e) {
  if (alpha != 0.0) {
    const double lo = (so.s0 - beta) / alpha, hi = (so.s1 - beta) / alpha;
    const double cmin = std::min(lo, hi), cmax = std::max(lo, hi);
    const double a = std::clamp(std::min(ua, ub), cmin, cmax), b = std::clamp(std::max(ua, ub), cmin, cmax);
    ua = a;
    ub = b;
  }
  const double db = so.B0.x * dir.x + so.B0.y * dir.y;
  const double run = std::abs(dir.z) > 1e-12 ? db / dir.z : 0.0;
  const auto onPlane = [&](double u) {
    const Vec2d p = pointOn(*so.section, facet, u);
    return p.x - p.y * run;
  };
  const double b0 = onPlane(ua), b1 = onPlane(ub);
  e.across = so.B0;
  e.at = so.F + so.B0 * (0.5 * (b0 + b1));
  e.halfWidth = 0.5 * std::abs(b1 - b0);
}

}  // namespace

double footprintMeasure(const SectionOptics& so, double x0, double x1) {
  const double lo = std::max(std::min(x0, x1), so.s0), hi = std::min(std::max(x0, x1), so.s1);
  if (!(hi > lo)) return 0.0;
  return so.weight ? std::max(0.0, so.weight->cdf(hi) - so.weight->cdf(lo))
                   : (hi - lo) / (so.s1 - so.s0);
}

void scatterFromFacet(const SectionOptics& so, const GrooveSettings& settings,
                      const TextureMetric& metric, int budget, const GlossySampling& glossy,
                      int facet, double u0, double u1, double alpha, double beta, const Vec3d& E,
                      double weight, bool groundRoot, BeamOutputs& out, BeamWork& w,
                      GrooveCounters& counters) {
  const UnifiedSection& sec = *so.section;
  w.stack.clear();
  w.perp.resize(sec.points.size());
  // The beams a specular facet sends on from its part [va, vb] (primary map
  // X = ka v + kb, measure m) that direction D reached after `depth`
  // bounces with throughput thr: reflected and refracted by splitAt, or
  // along directions sampled from a glossy lobe (6.3: the whole part goes
  // each way, weighed f cos / pdf / n); off the section (facet < 0) they
  // leave the surface at once.
  const auto scatter = [&](int j, const Vec3d& N, int32_t material, double va, double vb,
                           double ka, double kb, const Vec3d& D, const Vec3d& thr, int depth,
                           bool root, double m) {
    const FacetOptics* o = settings.opticsOf(material);
    if (!o || !o->scatters()) return;
    if (depth >= budget) {
      ++counters.depthExhausted;
      return;
    }
    const auto send = [&](const Vec3d& dir, const Vec3d& weightOf, bool specular) {
      if (!(weightOf.x > 0 || weightOf.y > 0 || weightOf.z > 0)) return;
      if (j < 0) {
        out.escapes.push_back({dir, thr * weightOf * m, depth + 1, root, specular});
        ++counters.beamEscapes;
        return;
      }
      w.stack.push_back({j, va, vb, ka, kb, dir, thr * weightOf, depth + 1, root, specular});
    };
    if (o->glossy) {  // opaque and rough: neither mirror nor glass
      if (!glossy.rng) return;
      const int n = depth == 0 ? glossy.first : 1;
      for (int k = 0; k < n; ++k) {
        ++counters.glossyDirections;
        Vec3d dir, f;
        if (sampleLobe(o->lobe, metric, N, D, *glossy.rng, dir, f)) send(dir, f * (1.0 / n), false);
      }
      return;
    }
    double c;
    const Vec3d R = metric.reflect(D, N, c);
    const bool inside = c < 0;  // arriving from within the solid
    if (!(std::abs(c) > 0)) return;
    const Split sp = splitAt(*o, std::abs(c), inside);
    send(R, sp.reflect, true);
    if (sp.cosOut > 0) send(metric.refract(D, N, sp.eta, sp.cosOut), sp.refract, true);
  };
  scatter(facet, sectionNormal(sec, facet, so.B0), so.material[facet], u0, u1, alpha, beta, -E,
          Vec3d{weight, weight, weight}, 0, groundRoot, 0.0);
  size_t followed = 0;
  while (!w.stack.empty()) {
    const BeamWork::Beam b = w.stack.back();
    w.stack.pop_back();
    if (++followed > kMaxBeamsPerFootprint) {
      ++counters.beamsTruncated;
      continue;
    }
    ++counters.beams;
    counters.depthReached = std::max(counters.depthReached, uint64_t(b.depth));
    const Vec2d d2{so.B0.x * b.dir.x + so.B0.y * b.dir.y, b.dir.z};
    const double len = std::hypot(d2.x, d2.y);
    const auto escape = [&](double m, double ua, double ub) {
      BeamEscape e{b.dir, b.throughput * m, b.depth, b.groundRoot, b.seesLights};
      if (so.strips) escapeSpan(so, b.facet, ua, ub, b.alpha, b.beta, b.dir, e);
      out.escapes.push_back(e);
      ++counters.beamEscapes;
    };
    if (!(len > 1e-300)) {  // along the grooves: nothing in the section is ahead
      escape(footprintMeasure(so, b.alpha * b.u0 + b.beta, b.alpha * b.u1 + b.beta), b.u0, b.u1);
      continue;
    }
    const Frame f{{d2.x / len, d2.y / len}};
    for (size_t k = 0; k < sec.points.size(); ++k) w.perp[k] = f.perp(sec.points[k]);
    const double p0 = f.perp(pointOn(sec, b.facet, b.u0)),
                 p1 = f.perp(pointOn(sec, b.facet, b.u1));
    if (!(std::abs(p1 - p0) > 0)) continue;  // edge-on: no width
    splitBeam(sec, so.top, so.bottom, f, b.facet, p0, p1, b.u0, b.u1, w);
    const auto uAt = [&](double x) { return b.u0 + (x - p0) / (p1 - p0) * (b.u1 - b.u0); };
    for (const BeamWork::Piece& pc : w.pieces) {
      const double ua = uAt(pc.x0), ub = uAt(pc.x1);
      const double m = footprintMeasure(so, b.alpha * ua + b.beta, b.alpha * ub + b.beta);
      if (!(m > kMinBeamMeasure)) {
        counters.beamsNegligible += m > 0;
        continue;
      }
      if (pc.facet == -1) {
        escape(m, ua, ub);
        continue;
      }
      // The hit facet's parameter v over the piece, and its primary map.
      int32_t material;
      Vec3d N;
      double va = 0, vb = 1;
      if (pc.facet >= 0) {
        const double pa = w.perp[size_t(pc.facet)], pb = w.perp[size_t(pc.facet) + 1];
        va = (pc.x0 - pa) / (pb - pa);
        vb = (pc.x1 - pa) / (pb - pa);
        material = so.material[pc.facet];
        N = sectionNormal(sec, pc.facet, so.B0);
      } else {
        ++counters.beamsBeyondSection;
        material = so.groundMaterial;
        N = {0, 0, 1};
      }
      const double ka = vb != va ? b.alpha * (ub - ua) / (vb - va) : 0.0;
      const double kb = b.alpha * ua + b.beta - ka * va;
      BeamHit h;
      h.normal = N;
      h.wo = -b.dir;
      h.throughput = b.throughput;
      h.ratio = m;
      h.material = material;
      h.litOffset = int32_t(out.hitLit.size());
      h.depth = b.depth;
      h.ground = pc.facet < 0 || so.ground[pc.facet];
      h.groundRoot = b.groundRoot;
      out.hits.push_back(h);
      if (pc.facet >= 0)
        litMeasures(so, pc.facet, va, vb, ka, kb, m, out);
      else  // beyond the section nothing is known to shadow the ground
        for (int k = 0; k < so.lightCount; ++k) out.hitLit.push_back(so.L[k].z > 0 ? m : 0.0);
      scatter(pc.facet, N, material, va, vb, ka, kb, b.dir, b.throughput, b.depth, b.groundRoot,
              m);
    }
  }
}

}  // namespace furrow
