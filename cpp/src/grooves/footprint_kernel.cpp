// The per-footprint algorithm over the grooves found in 4.1: parallel
// grooves share one cross-section plane (section 4.2); footprints holding
// crossings or ends take the polygon path of section 5 (intersections.h).
#include <algorithm>
#include <cmath>

#include "grooves/footprint_kernel.h"

namespace furrow {
namespace {

// 4.2: place each groove of a group on the common cross-section plane of
// the reference groove: scale, mirror when its tangent opposes T0, and
// translate by its signed offset from the footprint centre (equation 2).
void placeGroup(const GrooveSurface& surf, const GrooveQuery& q, const Vec2d& T0, const Vec2d& B0,
                double reach0, double reach1, GrooveScratch& s) {
  // Sized once for the whole group, then written by index (no push_back
  // chains in the per-footprint loop).
  size_t total = 0;
  for (int32_t gi : s.group) {
    const FoundGroove& g = s.found[size_t(gi)];
    total += size_t(surf.profiles[size_t(surf.pathProfile[size_t(g.path)])].pointCount);
  }
  s.placedPoints.resize(total);
  s.placed.resize(s.group.size());
  s.placedGroove.resize(s.group.size());
  size_t nPoints = 0, nPlaced = 0;
  for (int32_t gi : s.group) {
    const FoundGroove& g = s.found[size_t(gi)];
    const GrooveProfileData& pr = surf.profiles[size_t(surf.pathProfile[size_t(g.path)])];
    const double scale = g.at.scale;
    const bool mirrored = dot(g.at.T, T0) < 0;
    const double c = dot(B0, g.at.P - (q.F - g.shift));  // path position along B0
    const double left = mirrored ? c - scale * pr.bMax : c + scale * pr.bMin;
    const double right = mirrored ? c - scale * pr.bMin : c + scale * pr.bMax;
    if (right < reach0 || left > reach1 || !(scale > 0)) continue;  // cannot affect S
    const Vec2d* pts = &surf.profilePoints[size_t(pr.firstPoint)];
    Vec2d* out = &s.placedPoints[nPoints];
    for (int k = 0; k < pr.pointCount; ++k) {
      const Vec2d& p = pts[mirrored ? pr.pointCount - 1 - k : k];
      out[k] = {mirrored ? c - scale * p.x : c + scale * p.x, scale * p.y};
    }
    PlacedProfile& pp = s.placed[nPlaced];
    pp.points = out;  // placedPoints no longer grows: the pointer stays valid
    pp.count = pr.pointCount;
    pp.groove = int32_t(nPlaced);
    pp.mirrored = mirrored;
    s.placedGroove[nPlaced] = gi;
    nPoints += size_t(pr.pointCount);
    ++nPlaced;
  }
  s.placed.resize(nPlaced);
  s.placedGroove.resize(nPlaced);
  std::sort(s.placed.begin(), s.placed.end(), [](const PlacedProfile& a, const PlacedProfile& b) {
    return a.points[0].x < b.points[0].x;
  });
}

// 4.4: the normal (N_b, N_w) of section facet i, in texture space
// N_b B + N_w W (the rotation of equation 5 applied to (0, N_b, N_w)).
Vec3d sectionNormal(const UnifiedSection& sec, int i, const Vec2d& B0) {
  const Vec2d d = sec.points[size_t(i) + 1] - sec.points[size_t(i)];
  // Scaled by its largest component first: |d|^2 of a facet shorter than
  // ~1e-154 underflows to 0 and normalize() would return a zero normal
  // (docs/numerics.md). Unified sections have no repeated points (dm > 0).
  const double dm = std::max(std::abs(d.x), std::abs(d.y));
  const Vec2d n = dm > 0 ? normalize(Vec2d{-d.y / dm, d.x / dm}) : Vec2d{0, 1};
  return {n.x * B0.x, n.x * B0.y, n.y};
}

// 4.3 for one direction: the visible intervals of every facet, or all of
// every facet when nothing can be occluded from there (no sweep at all).
bool occlusionIntervals(const UnifiedSection& sec, double t, bool enabled,
                        std::vector<FacetInterval>& out) {
  const size_t n = size_t(sec.facetCount());
  out.resize(n);
  if (enabled && canOcclude(sec, t)) {
    visibleIntervals(sec, t, out.data());
    return true;
  }
  std::fill(out.begin(), out.end(), FacetInterval{0.0, 1.0});
  return false;
}

// Steps 2a-2c for one group of parallel grooves; appends contributions
// scaled by `weight`. Returns the group's groove coverage (sum of r_view
// over non-ground facets, unweighted).
double evaluateGroup(const GrooveSurface& surf, const GrooveSettings& settings,
                     const EffectPlan& plan, const GrooveQuery& q,
                     double weight, GrooveScratch& s, GrooveCounters& counters) {
  const FoundGroove& ref = s.found[size_t(s.group[0])];
  const Vec2d T0 = ref.at.T, B0{-T0.y, T0.x};  // B = W x T
  // Footprint segment S (4.2): the paper's, from the larger projected axis,
  // or the whole support of the projected box filter, weighed as a trapezoid.
  FootprintWeight fw{std::abs(dot(q.A1, B0)), std::abs(dot(q.A2, B0))};
  const bool trapezoid = settings.filter == FootprintFilter::Parallelogram;
  const double pm = std::max(trapezoid ? fw.halfWidth() : std::max(fw.a, fw.b), 1e-200);
  if (trapezoid && !(fw.halfWidth() > 1e-200)) fw = {pm, 0.0};
  const FootprintWeight* filterWeight = trapezoid ? &fw : nullptr;
  const double s0 = -pm, s1 = pm;
  const double tView = projectionSlope(B0, q.E);
  double tMax = std::abs(tView);
  for (int k = 0; k < q.lightCount; ++k)
    if (q.L[k].z > 0) tMax = std::max(tMax, std::abs(projectionSlope(B0, q.L[k])));
  const double reach = std::min((surf.h + surf.d) * tMax, 1e300);
  placeGroup(surf, q, T0, B0, s0 - reach, s1 + reach, s);
  if (s.placed.empty()) return 0.0;
  double bMin = s0, bMax = s1;
  for (const PlacedProfile& pp : s.placed) {
    bMin = std::min(bMin, pp.points[0].x);
    bMax = std::max(bMax, pp.points[pp.count - 1].x);
  }
  unifySection(s.placed.data(), int(s.placed.size()), bMin, bMax, s.section);
  const UnifiedSection& sec = s.section;
  const int nf = sec.facetCount();
  counters.facets += uint64_t(nf);

  counters.maskingSweeps += occlusionIntervals(sec, tView, plan.enabled(Effect::Masking), s.visible);
  s.ratios.resize(size_t(nf) * size_t(1 + q.lightCount));
  double* rView = s.ratios.data();
  facetRatios(sec, tView, s.visible.data(), nullptr, s0, s1, rView, filterWeight);
  for (int k = 0; k < q.lightCount; ++k) {
    double* rk = rView + size_t(nf) * size_t(k + 1);
    if (!(q.L[k].z > 0)) {  // light below the surface: nothing to compute
      std::fill(rk, rk + nf, 0.0);
      ++counters.lightsBelow;
      continue;
    }
    const double tL = projectionSlope(B0, q.L[k]);
    if (occlusionIntervals(sec, tL, plan.enabled(Effect::Shadowing), s.lit)) {
      ++counters.shadowSweeps;
      facetRatios(sec, tView, s.visible.data(), s.lit.data(), s0, s1, rk, filterWeight);
    } else {
      std::copy(rView, rView + nf, rk);
    }
  }

  double coverage = 0;
  const size_t firstOfGroup = s.facets.size();
  for (int i = 0; i < nf; ++i) {
    const FacetSource src = sec.sources[size_t(i)];
    bool any = rView[i] > 0;
    for (int k = 0; k < q.lightCount && !any; ++k) any = rView[size_t(nf) * size_t(k + 1) + size_t(i)] > 0;
    if (!any) continue;
    if (src.groove >= 0) coverage += rView[i];
    // Facets that share normal and material (the same profile facet of
    // several parallel grooves, or every ground facet) are merged.
    int64_t key = -1;
    int32_t material = surf.surfaceMaterial;
    if (src.groove >= 0) {
      const FoundGroove& g = s.found[size_t(s.placedGroove[size_t(src.groove)])];
      const int32_t profile = surf.pathProfile[size_t(g.path)];
      const GrooveProfileData& pr = surf.profiles[size_t(profile)];
      material = surf.facetMaterials[size_t(pr.firstFacet + src.facet)];
      const bool mirrored = dot(g.at.T, T0) < 0;  // as placed by placeGroup
      key = (int64_t(profile) * 2 + (mirrored ? 1 : 0)) * (int64_t(1) << 32) + src.facet;
    }
    const Vec3d normal = key < 0 ? Vec3d{0, 0, 1} : sectionNormal(sec, i, B0);
    accumulateFacet(s, firstOfGroup, key, normal, material, rView[i], rView + nf + i,
                    q.lightCount, weight, size_t(nf));
  }
  return coverage;
}

bool evaluateSection5(const GrooveSurface& surf, const EffectPlan& plan, const GrooveQuery& q,
                      double weight, GrooveScratch& s, GrooveCounters& counters);

// A footprint: by polygons (section 5) where it holds crossings or ends,
// else grouped into parallel grooves, each group evaluated on its unified
// cross-section (section 4). Returns false when no groove reaches it.
// Where section 5 is switched off or the footprint holds more strips than
// the polygon path takes, groups of non-parallel grooves are independent:
// composited as if their coverages c_g were uncorrelated, the ground keeps
// prod(1 - c_g) and the grooves share the rest.
bool evaluateSingle(const GrooveSurface& surf, const GrooveSettings& settings,
                    const EffectPlan& plan, const GrooveQuery& q,
                    double weight, GrooveScratch& s, GrooveCounters& counters) {
  const bool section5 = (plan.enabled(Effect::Intersections) && surf.anyNonParallel) ||
                        (plan.enabled(Effect::Ends) && surf.anyEnds);
  if (section5 && evaluateSection5(surf, plan, q, weight, s, counters)) return true;
  const size_t nFound = s.found.size(), firstFacet = s.facets.size();
  s.grouped.assign(nFound, 0);
  double groundKeep = 1.0, coverageSum = 0.0;
  int groups = 0;
  for (size_t i = 0; i < nFound; ++i) {
    if (s.grouped[i]) continue;
    s.group.clear();
    for (size_t j = i; j < nFound; ++j)
      if (!s.grouped[j] && std::abs(cross(s.found[i].at.T, s.found[j].at.T)) <= kParallelSin) {
        s.group.push_back(int32_t(j));
        s.grouped[j] = 1;
      }
    const size_t before = s.facets.size();
    const double c = evaluateGroup(surf, settings, plan, q, weight, s, counters);
    if (s.facets.size() == before) continue;
    if (groups++ > 0)  // the ground is represented once, by the first group
      s.facets.erase(std::remove_if(s.facets.begin() + long(before), s.facets.end(),
                                    [](const FacetContribution& f) { return f.ground; }),
                     s.facets.end());
    groundKeep *= 1.0 - std::min(c, 1.0);
    coverageSum += c;
  }
  if (groups > 1 && coverageSum > 0) {
    double ground = 0;
    for (size_t f = firstFacet; f < s.facets.size(); ++f)
      if (s.facets[f].ground) ground += s.facets[f].rView;
    const double grooveScale = (1.0 - groundKeep) / coverageSum;
    const double groundScale = ground > 0 ? groundKeep * weight / ground : 0.0;
    for (size_t f = firstFacet; f < s.facets.size(); ++f) {
      FacetContribution& fc = s.facets[f];
      const double k = fc.ground ? groundScale : grooveScale;
      fc.rView *= k;
      for (int l = 0; l < q.lightCount; ++l) s.rLit[size_t(fc.litOffset + l)] *= k;
    }
  }
  return groups > 0;
}

// The plain surface over a footprint (or part of one) with `weight`.
void addPlainGround(const GrooveSurface& surf, GrooveScratch& s, const GrooveQuery& q,
                    double weight) {
  FacetContribution fc;
  fc.normal = {0, 0, 1};
  fc.material = surf.surfaceMaterial;
  fc.ground = true;
  fc.rView = weight;
  fc.litOffset = int32_t(s.rLit.size());
  for (int l = 0; l < q.lightCount; ++l) s.rLit.push_back(q.L[l].z > 0 ? weight : 0.0);
  s.facets.push_back(fc);
}

// 5: detection (5.1) and, where the footprint holds crossings or ends, the
// polygon path. Returns false when it holds neither, when that effect is
// switched off, or when polygons cannot take it (grazing, too many strips):
// the caller then evaluates it by groups, as in section 4.
bool evaluateSection5(const GrooveSurface& surf, const EffectPlan& plan, const GrooveQuery& q,
                      double weight, GrooveScratch& s, GrooveCounters& counters) {
  IntersectionScratch& x = s.section5;
  // The footprint polygon (5.2): the pixel's projected quadrilateral, exact
  // for the box filter (the paper approximates it by a rhombus).
  ConvexPolygon foot;
  foot.push(q.A1 * -1.0 - q.A2);
  foot.push(q.A1 - q.A2);
  foot.push(q.A1 + q.A2);
  foot.push(q.A2 - q.A1);
  if (cross(foot.v[1] - foot.v[0], foot.v[2] - foot.v[0]) < 0) std::reverse(foot.v, foot.v + 4);
  if (!(foot.area() > 0)) return false;
  Section5Region region;
  const bool polygons = section5Region(surf, q, foot, region);
  const Section5Kinds kinds = findStrips(surf, q, region.lo, region.hi, x);
  const bool crossing = kinds.crossings + kinds.bends > 0;
  const bool end = kinds.intersectedEnds + kinds.isolatedEnds + kinds.corners > 0;
  if (!crossing && !end) return false;
  ++counters.intersectionOrEnd;
  if (!((crossing && plan.enabled(Effect::Intersections)) || (end && plan.enabled(Effect::Ends))))
    return false;
  if (!polygons || x.strips.size() > size_t(kMaxSection5Strips)) {
    ++counters.section5Fallbacks;
    return false;
  }
  ++counters.section5Footprints;
  counters.crossings += uint64_t(kinds.crossings);
  counters.intersectedEnds += uint64_t(kinds.intersectedEnds);
  counters.isolatedEnds += uint64_t(kinds.isolatedEnds);
  counters.corners += uint64_t(kinds.corners);
  buildFaces(surf, q, region, foot.area(), x, counters);
  counters.facets += x.faces.size();
  polygonRatios(surf, plan, q, foot, weight, x, s, counters);
  return true;
}

}  // namespace

void accumulateFacet(GrooveScratch& s, size_t first, int64_t key, const Vec3d& normal,
                     int32_t material, double rView, const double* rLit, int lightCount,
                     double weight, size_t litStride) {
  // Pieces of one facet merge only when their normals agree: a sliver left
  // by rounding where two grooves touch (a few ulps long) has a meaningless
  // direction and must not lend it to the whole facet (docs/numerics.md).
  size_t slot = first;
  while (slot < s.facets.size() &&
         !(s.facets[slot].key == key &&
           dot(s.facets[slot].normal - normal, s.facets[slot].normal - normal) <= 1e-12))
    ++slot;
  if (slot == s.facets.size()) {
    FacetContribution fc;
    fc.key = key;
    fc.ground = key == -1;
    fc.material = material;
    fc.normal = normal;
    fc.litOffset = int32_t(s.rLit.size());
    s.rLit.resize(s.rLit.size() + size_t(lightCount), 0.0);
    s.facets.push_back(fc);
  }
  FacetContribution& fc = s.facets[slot];
  fc.rView += rView * weight;
  for (int k = 0; k < lightCount; ++k)
    s.rLit[size_t(fc.litOffset + k)] += rLit[size_t(k) * litStride] * weight;
}

bool evaluateFootprint(const GrooveSurface& surf, const GrooveSettings& settings,
                       const EffectPlan& plan, const GrooveQuery& q, GrooveScratch& s,
                       GrooveCounters& counters) {
  ++counters.footprints;
  s.facets.clear();
  s.rLit.clear();
  findGrooves(surf, plan, q, s, counters);
  if (s.found.empty() && !s.pastEnd) return false;
  ++counters.footprintsWithGrooves;
  counters.grooves += s.found.size();

  // 4.2: oversample where the straight, constant-scale approximation is
  // poor: curvature x footprint size, or relative scale change across it.
  int k = 1;
  if (plan.enabled(Effect::Oversampling)) {
    const double size = std::max(length(q.A1), length(q.A2)) * 2.0;
    double worst = 0;
    for (const FoundGroove& g : s.found) {
      worst = std::max(worst, g.at.curvature * size);
      if (g.at.scale > 0) worst = std::max(worst, g.at.scaleRate * size / g.at.scale);
    }
    // min in double before the conversion: the curvature at a cusp of a
    // degenerate Bezier is unbounded and int(huge) is undefined.
    if (worst > settings.oversamplingTolerance)
      k = int(std::min(double(settings.maxOversampling),
                       std::ceil(worst / settings.oversamplingTolerance)));
  }
  if (k <= 1) return evaluateSingle(surf, settings, plan, q, 1.0, s, counters);

  ++counters.oversampledFootprints;
  const double w = 1.0 / double(k * k);
  bool any = false;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      GrooveQuery sub = q;
      const double fi = (2.0 * i + 1.0) / k - 1.0, fj = (2.0 * j + 1.0) / k - 1.0;
      sub.F = q.F + q.A1 * fi + q.A2 * fj;
      sub.A1 = q.A1 * (1.0 / k);
      sub.A2 = q.A2 * (1.0 / k);
      ++counters.subFootprints;
      GrooveCounters scratchCounters;  // sub-footprints are not footprints
      findGrooves(surf, plan, sub, s, scratchCounters);
      counters.peakEnlargements += scratchCounters.peakEnlargements;
      if ((!s.found.empty() || s.pastEnd) &&
          evaluateSingle(surf, settings, plan, sub, w, s, counters)) {
        any = true;
        continue;
      }
      addPlainGround(surf, s, sub, w);  // this part of the footprint sees the plain surface
    }
  return any || !s.facets.empty();
}

}  // namespace furrow
