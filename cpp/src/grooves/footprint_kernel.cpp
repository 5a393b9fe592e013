// The per-footprint algorithm over the grooves found in 4.1: parallel
// grooves share one cross-section plane (section 4.2); footprints holding
// crossings or ends take the polygon path of section 5 (intersections.h).
#include <algorithm>
#include <cmath>

#include "grooves/array_copies.h"
#include "grooves/footprint_kernel.h"
#include "grooves/glossy_lobe.h"
#include "grooves/periodic_run.h"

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
    total += size_t(surf.profiles[size_t(g.profile)].pointCount);
  }
  s.placedPoints.resize(total);
  s.placed.resize(s.group.size());
  s.placedGroove.resize(s.group.size());
  size_t nPoints = 0, nPlaced = 0;
  for (int32_t gi : s.group) {
    const FoundGroove& g = s.found[size_t(gi)];
    const GrooveProfileData& pr = surf.profiles[size_t(g.profile)];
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

// w -> -w: the section seen from below as if from above (section 6).
void flipHeights(UnifiedSection& sec) {
  for (Vec2d& p : sec.points) p.y = -p.y;
}

// Section 6: each facet's material and ground flag on the unified section
// s.section; true when some facet is a mirror, glass or sampled glossy
// (then beams are traced).
bool sectionMaterials(const GrooveSurface& surf, const GrooveSettings& settings,
                      GrooveScratch& s) {
  const UnifiedSection& sec = s.section;
  const size_t nf = size_t(sec.facetCount());
  s.sectionMaterial.resize(nf);
  s.sectionGround.resize(nf);
  bool mirror = false;
  for (size_t i = 0; i < nf; ++i) {
    const FacetSource src = sec.sources[i];
    int32_t material = surf.surfaceMaterial;
    if (src.groove >= 0) {
      const FoundGroove& g = s.found[size_t(s.placedGroove[size_t(src.groove)])];
      const GrooveProfileData& pr = surf.profiles[size_t(g.profile)];
      material = surf.facetMaterials[size_t(pr.firstFacet + src.facet)];
    }
    s.sectionMaterial[i] = material;
    s.sectionGround[i] = src.groove < 0;
    const FacetOptics* o = settings.opticsOf(material);
    mirror = mirror || (o && o->scatters());
  }
  return mirror;
}

// 6.3: a camera footprint's glossy facets send groove:glossyDirections
// directions each, deeper footprints (seen after a bounce) one.
GlossySampling glossySampling(const GrooveSettings& settings, const GrooveQuery& q) {
  return {q.rng, q.bounces == 0 ? settings.glossyDirections : 1};
}

// 6.1, first bounce: the beams from every specular (or sampled glossy)
// facet's part that the viewer sees inside the footprint S.
void reflectVisibleFacets(const SectionOptics& so, const GrooveSettings& settings,
                          const GrooveQuery& q, double tView, double weight, GrooveScratch& s,
                          GrooveCounters& counters) {
  static const TextureMetric kOrthonormal;
  const TextureMetric& metric = q.metric ? *q.metric : kOrthonormal;
  const UnifiedSection& sec = *so.section;
  for (int i = 0; i < sec.facetCount(); ++i) {
    const FacetOptics* o = settings.opticsOf(so.material[i]);
    const FacetInterval& vis = s.visible[size_t(i)];
    if (!o || !o->scatters() || !(vis.u0 < vis.u1)) continue;
    const Vec2d a = sec.points[size_t(i)], b = sec.points[size_t(i) + 1];
    const double xi = a.x - a.y * tView, xj = b.x - b.y * tView;
    if (!(xj > xi)) continue;  // edge-on or facing away
    const double lo = std::max(xi + vis.u0 * (xj - xi), so.s0);
    const double hi = std::min(xi + vis.u1 * (xj - xi), so.s1);
    if (!(hi > lo)) continue;
    scatterFromFacet(so, settings, metric, settings.maxDepth - q.bounces,
                     glossySampling(settings, q), i, (lo - xi) / (xj - xi), (hi - xi) / (xj - xi),
                     xj - xi, xi, q.E, weight, so.ground[i] != 0, s.beams, s.beamWork, counters);
  }
}

// 6.1 on the section in s.section, whose view-visible intervals are in
// s.visible: every light's lit intervals, then the beams.
void traceSectionBeams(const GrooveSurface& surf, const GrooveSettings& settings,
                       const EffectPlan& plan, const GrooveQuery& q, const Vec2d& B0,
                       double tView, double s0, double s1, const FootprintWeight* filterWeight,
                       double weight, GrooveScratch& s, GrooveCounters& counters) {
  const UnifiedSection& sec = s.section;
  const size_t nf = size_t(sec.facetCount());
  s.litAll.resize(nf * size_t(q.lightCount));
  for (int k = 0; k < q.lightCount; ++k) {
    FacetInterval* litK = s.litAll.data() + nf * size_t(k);
    if (!(q.L[k].z > 0)) {
      std::fill(litK, litK + nf, FacetInterval{0.0, 0.0});
      continue;
    }
    occlusionIntervals(sec, projectionSlope(B0, q.L[k]), plan.enabled(Effect::Shadowing), s.lit);
    std::copy(s.lit.begin(), s.lit.end(), litK);
  }
  SectionOptics so;
  so.section = &sec;
  so.B0 = B0;
  so.material = s.sectionMaterial.data();
  so.ground = s.sectionGround.data();
  so.lit = s.litAll.data();
  so.L = q.L;
  so.lightCount = q.lightCount;
  so.groundMaterial = surf.surfaceMaterial;
  so.s0 = s0;
  so.s1 = s1;
  so.weight = filterWeight;
  so.top = surf.h;
  so.bottom = -surf.d;
  so.F = q.F;
  so.strips = plan.enabled(Effect::Transmission);
  s.beamWork.reachNeeded = 0;
  reflectVisibleFacets(so, settings, q, tView, weight, s, counters);
}

// Section 6.1 for one group after its direct ratios. The footprint's own
// section holds every facet a reflected beam can meet when nothing
// protrudes (a ray leaving a groove upwards is free, one going down stays in
// its groove); when some ray left it inside the layer where the surface
// lies (below a peak, or refracted into the solid above the deepest
// groove), the grooves parallel to the group out to where it went are
// placed on a wider section and the beams traced again there (counted; on
// a repeating pattern at most half a tile away, where the grid lists each
// path once).
void groupBeams(const GrooveSurface& surf, const GrooveSettings& settings,
                const EffectPlan& plan, const GrooveQuery& q, const Vec2d& T0, const Vec2d& B0,
                double tView, double s0, double s1, const FootprintWeight* filterWeight,
                double weight, GrooveScratch& s, GrooveCounters& counters) {
  if (!sectionMaterials(surf, settings, s)) return;
  // tView is the slope the view sweep used (of the flipped section for a
  // view from inside); on the real section a point projects with -tView.
  const bool inside = q.E.z < 0;
  const double tReal = inside ? -tView : tView;
  BeamOutputs& out = s.beams;
  const size_t hits = out.hits.size(), lit = out.hitLit.size(), escapes = out.escapes.size();
  // A wider section traces the same glossy directions again (6.3): the
  // choice to widen must not select the samples.
  const Rng drawn = q.rng ? *q.rng : Rng(0, 0);
  traceSectionBeams(surf, settings, plan, q, B0, tReal, s0, s1, filterWeight, weight, s,
                    counters);
  const double needed = s.beamWork.reachNeeded;
  if (!(needed > 0)) return;
  out.hits.resize(hits);
  out.hitLit.resize(lit);
  out.escapes.resize(escapes);
  if (q.rng) *q.rng = drawn;
  ++counters.sectionsWidened;
  const Vec2d cells = surf.grid.cellSize();
  const double extent = std::hypot(cells.x * surf.grid.resU(), cells.y * surf.grid.resV());
  // Wider than the footprint's own section on both sides (which its 4.1
  // box's enlargements may have made lopsided), and found with the same
  // enlargements: a superset of the grooves traced so far.
  const double held = std::max(std::abs(s.section.points.front().x),
                               std::abs(s.section.points.back().x));
  const double R = std::min(std::max(needed, held) + surf.w, surf.repeat ? 0.45 : extent + surf.w);
  GrooveQuery wide = q;
  wide.A1 = B0 * R;
  wide.A2 = T0 * (std::abs(dot(q.A1, T0)) + std::abs(dot(q.A2, T0)));
  // The footprint's own grooves are still the caller's (s.found).
  std::swap(s.found, s.wideFound);
  GrooveCounters findCounters;
  findGrooves(surf, plan, wide, s, findCounters);
  s.group.clear();
  for (size_t j = 0; j < s.found.size(); ++j)
    if (std::abs(cross(s.found[j].at.T, T0)) <= kParallelSin) s.group.push_back(int32_t(j));
  if (!s.group.empty()) {
    placeGroup(surf, q, T0, B0, -R, R, s);
    double bMin = s0, bMax = s1;
    for (const PlacedProfile& pp : s.placed) {
      bMin = std::min(bMin, pp.points[0].x);
      bMax = std::max(bMax, pp.points[pp.count - 1].x);
    }
    unifySection(s.placed.data(), int(s.placed.size()), bMin, bMax, s.section);
    sectionMaterials(surf, settings, s);
    if (inside) flipHeights(s.section);
    occlusionIntervals(s.section, tView, plan.enabled(Effect::Masking), s.visible);
    if (inside) flipHeights(s.section);
    traceSectionBeams(surf, settings, plan, q, B0, tReal, s0, s1, filterWeight, weight, s,
                      counters);
  }
  std::swap(s.found, s.wideFound);
}

// The runs of the group (FoundGroove::array) replaced by their copies.
void expandGroupRuns(const GrooveSurface& surf, const GrooveQuery& q, GrooveScratch& s) {
  const size_t n = s.group.size();
  for (size_t i = 0; i < n; ++i) {
    const size_t gi = size_t(s.group[i]);
    if (s.found[gi].array < 0) continue;
    const size_t first = s.found.size();
    expandRun(surf, q, gi, s);
    s.group[i] = int32_t(first);
    for (size_t j = first + 1; j < s.found.size(); ++j) s.group.push_back(int32_t(j));
  }
}

// Steps 2a-2c for one group of parallel grooves; appends contributions
// scaled by `weight`. Returns the group's groove coverage (sum of r_view
// over non-ground facets, unweighted).
double evaluateGroup(const GrooveSurface& surf, const GrooveSettings& settings,
                     const EffectPlan& plan, const GrooveQuery& q,
                     double weight, GrooveScratch& s, GrooveCounters& counters) {
  const FoundGroove& ref = s.found[size_t(s.group[0])];
  SectionFrame f;
  f.T0 = ref.at.T;
  f.B0 = {-f.T0.y, f.T0.x};  // B = W x T
  const Vec2d T0 = f.T0, B0 = f.B0;
  // Footprint segment S (4.2): the paper's, from the larger projected axis,
  // or the whole support of the projected box filter, weighed as a trapezoid.
  // A pixel filter other than the box always weighs the whole support.
  FootprintWeight fw{std::abs(dot(q.A1, B0)), std::abs(dot(q.A2, B0)), q.filter};
  const bool trapezoid = settings.filter == FootprintFilter::Parallelogram || q.filter;
  const double pm = std::max(trapezoid ? fw.halfWidth() : std::max(fw.a, fw.b), 1e-200);
  if (trapezoid && !(fw.halfWidth() > 1e-200)) fw = {pm, 0.0, q.filter};
  f.weight = trapezoid ? &fw : nullptr;
  f.s0 = -pm;
  f.s1 = pm;
  const double s0 = f.s0, s1 = f.s1;
  // Section 6: a view from within the solid (a ray through glass meeting
  // the surface from below, E.w < 0) sees the heightfield from underneath:
  // the first crossing from below, which is the view from above of the
  // section with w -> -w (the paper's inverted masking order). Such a view
  // is evaluated on the flipped section; no light reaches it directly.
  f.inside = q.E.z < 0;
  const bool inside = f.inside;
  f.tView = projectionSlope(B0, inside ? Vec3d{q.E.x, q.E.y, -q.E.z} : q.E);
  const double tView = f.tView;
  double tMax = std::abs(tView);
  for (int k = 0; k < q.lightCount; ++k)
    if (q.L[k].z > 0) tMax = std::max(tMax, std::abs(projectionSlope(B0, q.L[k])));
  f.reach = std::min((surf.h + surf.d) * tMax, 1e300);
  double coverage = 0;
  if (s.group.size() == 1 && ref.array >= 0 &&
      evaluatePeriodicRun(surf, settings, plan, q, f, weight, s, counters, coverage))
    return coverage;
  expandGroupRuns(surf, q, s);
  placeGroup(surf, q, T0, B0, s0 - f.reach, s1 + f.reach, s);
  if (s.placed.empty()) return 0.0;
  double bMin = s0, bMax = s1;
  for (const PlacedProfile& pp : s.placed) {
    bMin = std::min(bMin, pp.points[0].x);
    bMax = std::max(bMax, pp.points[pp.count - 1].x);
  }
  unifySection(s.placed.data(), int(s.placed.size()), bMin, bMax, s.section);
  if (inside) flipHeights(s.section);
  const UnifiedSection& sec = s.section;
  const int nf = sec.facetCount();
  sectionRatios(sec, f, q, plan, s, counters, nullptr);
  const double* rView = s.ratios.data();
  const size_t firstOfGroup = s.facets.size();
  for (int i = 0; i < nf; ++i) {
    const FacetSource src = sec.sources[size_t(i)];
    int32_t profile = -1;
    bool mirrored = false;
    if (src.groove >= 0) {
      const FoundGroove& g = s.found[size_t(s.placedGroove[size_t(src.groove)])];
      profile = g.profile;
      mirrored = dot(g.at.T, T0) < 0;  // as placed by placeGroup
    }
    if (addSectionFacet(surf, sec, i, f, profile, mirrored, rView + i, size_t(nf), q, weight,
                        firstOfGroup, s) &&
        src.groove >= 0)
      coverage += rView[i];
  }
  if (inside) flipHeights(s.section);  // the beams follow the real surface
  if (plan.enabled(Effect::Indirect) || plan.enabled(Effect::GlossyIndirect))
    groupBeams(surf, settings, plan, q, T0, B0, tView, s0, s1, f.weight, weight, s, counters);
  return coverage;
}

bool evaluateSection5(const GrooveSurface& surf, const GrooveSettings& settings,
                      const EffectPlan& plan, const GrooveQuery& q, double weight,
                      GrooveScratch& s, GrooveCounters& counters, bool borderOnly = false);

// A footprint in which 4.1 finds no groove may still reach the UV border
// where a groove runs off it within the section-5 region (which the view
// and the lights sweep wider than 4.1's box): the polygon path takes it
// then, as it takes its neighbours (evaluateSection5's border rule), so
// that which footprints are clipped to the border does not depend on how
// 4.1 lists the grooves (an array or its copies as paths).
bool evaluateBorderOnly(const GrooveSurface& surf, const GrooveSettings& settings,
                        const EffectPlan& plan, const GrooveQuery& q, double weight,
                        GrooveScratch& s, GrooveCounters& counters) {
  return surf.domain.bounded() && q.E.z >= 0 &&
         evaluateSection5(surf, settings, plan, q, weight, s, counters, true);
}

// Drops the beam records from `first` on whose chain started on the ground.
template <class Record>
void eraseGroundRooted(std::vector<Record>& records, size_t first) {
  records.erase(std::remove_if(records.begin() + long(first), records.end(),
                               [](const Record& r) { return r.groundRoot; }),
                records.end());
}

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
  // The polygon path takes views from above only: one from within the
  // solid (section 6, through glass) is evaluated by groups.
  const bool section5 = q.E.z >= 0 &&
                        ((plan.enabled(Effect::Intersections) && surf.anyNonParallel) ||
                         (plan.enabled(Effect::Ends) && surf.anyEnds) || surf.domain.bounded());
  if (section5 && evaluateSection5(surf, settings, plan, q, weight, s, counters)) return true;
  const size_t nFound = s.found.size(), firstFacet = s.facets.size();
  const size_t firstHit = s.beams.hits.size(), firstEscape = s.beams.escapes.size();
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
    const size_t before = s.facets.size(), hitsBefore = s.beams.hits.size(),
                 escapesBefore = s.beams.escapes.size();
    const double c = evaluateGroup(surf, settings, plan, q, weight, s, counters);
    if (s.facets.size() == before) continue;
    if (groups++ > 0) {  // the ground is represented once, by the first group
      s.facets.erase(std::remove_if(s.facets.begin() + long(before), s.facets.end(),
                                    [](const FacetContribution& f) { return f.ground; }),
                     s.facets.end());
      eraseGroundRooted(s.beams.hits, hitsBefore);
      eraseGroundRooted(s.beams.escapes, escapesBefore);
    }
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
    // Section 6: what the facets reflect is composited with them.
    for (size_t h = firstHit; h < s.beams.hits.size(); ++h) {
      BeamHit& b = s.beams.hits[h];
      b.throughput *= b.groundRoot ? groundScale : grooveScale;
    }
    for (size_t e = firstEscape; e < s.beams.escapes.size(); ++e) {
      BeamEscape& b = s.beams.escapes[e];
      b.weight *= b.groundRoot ? groundScale : grooveScale;
    }
  }
  return groups > 0;
}

// Section 6.2 for a flat facet of normal N covering `ratio` of the
// footprint: what it reflects and refracts (or, glossy, the directions
// sampled from its lobe, 6.3) leaves the surface (nothing of the grooves is
// in the way on plain ground; on the polygon path this is the first bounce
// only, counted as approximated). N is the facet's outward normal.
void scatterFlat(const GrooveSettings& settings, const EffectPlan& plan, const GrooveQuery& q,
                 const Vec3d& N, int32_t material, double ratio, bool ground, GrooveScratch& s,
                 GrooveCounters& counters) {
  const FacetOptics* o = settings.opticsOf(material);
  if (!(plan.enabled(Effect::Indirect) || plan.enabled(Effect::GlossyIndirect)) || !o ||
      !o->scatters() || !(ratio > 0))
    return;
  if (settings.maxDepth - q.bounces < 1) {
    ++counters.depthExhausted;
    return;
  }
  static const TextureMetric kOrthonormal;
  const TextureMetric& metric = q.metric ? *q.metric : kOrthonormal;
  const auto send = [&](const Vec3d& dir, const Vec3d& w, bool specular) {
    if (!(w.x > 0 || w.y > 0 || w.z > 0)) return;
    s.beams.escapes.push_back({dir, w * ratio, 1, ground, specular});
    ++counters.beamEscapes;
    counters.depthReached = std::max(counters.depthReached, uint64_t(1));
  };
  if (o->glossy) {
    const GlossySampling g = glossySampling(settings, q);
    if (!g.rng) return;
    for (int k = 0; k < g.first; ++k) {
      ++counters.glossyDirections;
      Vec3d dir, f;
      // A direction into the surface (a slanted polygon facet's) is blocked.
      if (sampleLobe(o->lobe, metric, N, -q.E, *g.rng, dir, f) && dir.z > 0)
        send(dir, f * (1.0 / g.first), false);
    }
    return;
  }
  // Seen from within the solid (section 6: E.w < 0, a ray through glass
  // meeting the plain ground from below, as an oversampled cell beyond the
  // grooves may) the ray arrives on the far side of N = W: it leaves the
  // denser medium, as scatterFromFacet's beams from below do (total
  // internal reflection past the critical angle).
  const bool inside = q.E.z < 0;
  double c;
  const Vec3d R = metric.reflect(-q.E, N, c);
  if (!(inside ? c < 0 : c > 0)) return;
  const Split sp = splitAt(*o, std::abs(c), inside);
  send(R, sp.reflect, true);
  if (sp.cosOut > 0) send(metric.refract(-q.E, N, sp.eta, sp.cosOut), sp.refract, true);
}

// The plain surface over a footprint (or part of one) with `weight`. Its
// normal faces the viewer, as the section's facets do: seen from within the
// solid (E.z < 0, section 6) that is -W (scatterFlat takes the outward W).
void addPlainGround(const GrooveSurface& surf, const GrooveSettings& settings,
                    const EffectPlan& plan, GrooveScratch& s, const GrooveQuery& q,
                    double weight, GrooveCounters& counters) {
  scatterFlat(settings, plan, q, {0, 0, 1}, surf.surfaceMaterial, weight, true, s, counters);
  FacetContribution fc;
  fc.normal = {0, 0, q.E.z < 0 ? -1.0 : 1.0};
  fc.material = surf.surfaceMaterial;
  fc.ground = true;
  fc.rView = weight;
  fc.litOffset = int32_t(s.rLit.size());
  for (int l = 0; l < q.lightCount; ++l) s.rLit.push_back(q.L[l].z > 0 ? weight : 0.0);
  s.facets.push_back(fc);
}

// The footprint polygon (5.2), relative to its centre and counter-clockwise:
// the pixel's projected quadrilateral, exact for the box filter (the paper
// approximates it by a rhombus).
ConvexPolygon footprintPolygon(const GrooveQuery& q) {
  ConvexPolygon foot;
  foot.push(q.A1 * -1.0 - q.A2);
  foot.push(q.A1 - q.A2);
  foot.push(q.A1 + q.A2);
  foot.push(q.A2 - q.A1);
  if (cross(foot.v[1] - foot.v[0], foot.v[2] - foot.v[0]) < 0) std::reverse(foot.v, foot.v + 4);
  return foot;
}

// The share of the footprint's area over the UV domain D (planes: scratch)
// and, where it is below 1, the centroid of the rest relative to F.
double insideShare(const UvDomain& domain, const GrooveQuery& q, std::vector<HalfPlane>& planes,
                   Vec2d& outsideAt) {
  outsideAt = {0, 0};
  const Vec2d e{std::abs(q.A1.x) + std::abs(q.A2.x), std::abs(q.A1.y) + std::abs(q.A2.y)};
  if (domain.holds(q.F - e, q.F + e)) return 1.0;  // the usual footprint, well inside
  ConvexPolygon foot = footprintPolygon(q);
  const double area = foot.area();
  if (!(area > 0)) return 1.0;
  domain.relativeTo(q.F, planes);
  for (const HalfPlane& h : planes) foot = clip(foot, h);
  const double inside = std::clamp(foot.area() / area, 0.0, 1.0);
  // The whole footprint's centroid is F: the rest's balances the inside's.
  if (inside > 0 && inside < 1) outsideAt = foot.centroid() * (-inside / (1.0 - inside));
  return inside;
}

// Cells per axis of a section-5 footprint under a pixel filter other than
// the box: the polygon path measures areas (the box), so each cell is
// uniform and weighs the filter's mass over it (a midpoint rule in the
// filter; docs/grooves.md gives its measured error).
constexpr int kFilterCells = 4;

// The weight of cell (i, j) of k x k over the footprint's [-1, 1]^2: the
// separable filter's exact mass over it, 1 / k^2 for the box (null).
double cellWeight(const PixelFilter* f, int i, int j, int k) {
  if (!f) return 1.0 / double(k * k);
  const auto mass = [&](int c) { return f->cdf(2.0 * (c + 1) / k - 1.0) - f->cdf(2.0 * c / k - 1.0); };
  return mass(i) * mass(j);
}

// The footprint as k x k cells (4.2's oversampling, and section 5 under a
// pixel filter), each evaluated uniformly with weight x its mass.
bool evaluateCells(const GrooveSurface& surf, const GrooveSettings& settings,
                   const EffectPlan& plan, const GrooveQuery& q, int k, double weight,
                   GrooveScratch& s, GrooveCounters& counters) {
  bool any = false;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      GrooveQuery sub = q;
      const double fi = (2.0 * i + 1.0) / k - 1.0, fj = (2.0 * j + 1.0) / k - 1.0;
      sub.F = q.F + q.A1 * fi + q.A2 * fj;
      sub.A1 = q.A1 * (1.0 / k);
      sub.A2 = q.A2 * (1.0 / k);
      sub.filter = nullptr;  // uniform within a cell, the filter's mass over it as its weight
      const double w = weight * cellWeight(q.filter, i, j, k);
      ++counters.subFootprints;
      GrooveCounters scratchCounters;  // sub-footprints are not footprints
      findGrooves(surf, plan, sub, s, scratchCounters, settings.periodicRuns);
      counters.peakEnlargements += scratchCounters.peakEnlargements;
      if ((!s.found.empty() || s.pastEnd) &&
          evaluateSingle(surf, settings, plan, sub, w, s, counters)) {
        any = true;
        continue;
      }
      if (s.found.empty() && !s.pastEnd &&
          evaluateBorderOnly(surf, settings, plan, sub, w, s, counters)) {
        any = true;
        continue;
      }
      addPlainGround(surf, settings, plan, s, sub, w, counters);  // this part sees the plain surface
    }
  return any || !s.facets.empty();
}

// 5: detection (5.1) and, where the footprint holds crossings or ends, the
// polygon path. Returns false when it holds neither, when that effect is
// switched off, or when polygons cannot take it (grazing, too many strips):
// the caller then evaluates it by groups, as in section 4.
bool evaluateSection5(const GrooveSurface& surf, const GrooveSettings& settings,
                      const EffectPlan& plan, const GrooveQuery& q, double weight,
                      GrooveScratch& s, GrooveCounters& counters, bool borderOnly) {
  IntersectionScratch& x = s.section5;
  const ConvexPolygon foot = footprintPolygon(q);
  if (!(foot.area() > 0)) return false;
  Section5Region region;
  const bool polygons = section5Region(surf, q, foot, region);
  // A region reaching past the surface's UV border with a groove running
  // off it there takes the polygon path whatever else it holds: its faces
  // are clipped to the border.
  const bool nearBorder = !surf.domain.holds(region.lo + q.F, region.hi + q.F);
  // Parallel straight arrays: no end in reach means nothing for section 5,
  // found analytically instead of by collecting the strips.
  if (borderOnly && !nearBorder) return false;
  if (!nearBorder && surf.straightArraysOnly &&
      !arrayEndsNear(surf, region.lo + q.F, region.hi + q.F))
    return false;
  const Section5Kinds kinds = findStrips(surf, q, region.lo, region.hi, x);
  if (nearBorder) surf.domain.relativeTo(q.F, s.domainPlanes);
  const bool border = nearBorder && stripsCrossBorder(surf, s.domainPlanes, region, x.strips);
  if (borderOnly && !border) return false;
  const bool crossing = kinds.crossings + kinds.bends > 0;
  const bool end = kinds.intersectedEnds + kinds.isolatedEnds + kinds.corners > 0;
  if (!crossing && !end && !border) return false;
  if (crossing || end) ++counters.intersectionOrEnd;
  if (!border &&
      !((crossing && plan.enabled(Effect::Intersections)) || (end && plan.enabled(Effect::Ends))))
    return false;
  if (!polygons || x.strips.size() > size_t(kMaxSection5Strips)) {
    counters.borderFallbacks += border;
    ++counters.section5Fallbacks;
    return false;
  }
  // The polygons' ratios are areas (the box): under another pixel filter
  // the footprint is split into cells, each uniform with the filter's mass
  // over it as its weight (docs/grooves.md: a midpoint rule, measured).
  if (q.filter) return evaluateCells(surf, settings, plan, q, kFilterCells, weight, s, counters);
  ++counters.section5Footprints;
  counters.crossings += uint64_t(kinds.crossings);
  counters.intersectedEnds += uint64_t(kinds.intersectedEnds);
  counters.isolatedEnds += uint64_t(kinds.isolatedEnds);
  counters.corners += uint64_t(kinds.corners);
  x.open = region.open = border;
  footprintFaces(surf, q, region, foot.area(), x, counters);
  if (border) {
    ++counters.borderFootprints;
    clipFacesToDomain(s.domainPlanes, x.faces);
    s.borderClipped = true;
  }
  counters.facets += x.faces.size();
  const size_t firstFacet = s.facets.size();
  s.backSeen = 0;
  if (settings.section5Footprint == Section5Footprint::Segments) {
    ++counters.section5SegmentFootprints;
    segmentRatios(surf, plan, q, weight, x, s);
  } else {
    polygonRatios(surf, plan, q, foot, weight, x, s, counters);
  }
  if (border) {  // what sees no facet, front or back, goes on to the scene behind
    double seen = s.backSeen;
    for (size_t f = firstFacet; f < s.facets.size(); ++f) seen += s.facets[f].rView;
    s.offSurface += std::max(weight - seen, 0.0);
  }
  // Section 6 on polygons is not built yet: each mirror facet's visible
  // share reflects once, straight out of the surface (counted).
  for (size_t f = firstFacet; f < s.facets.size(); ++f) {
    const FacetContribution& fc = s.facets[f];
    const size_t escapes = s.beams.escapes.size();
    scatterFlat(settings, plan, q, fc.normal, fc.material, fc.rView, fc.ground, s, counters);
    counters.beamsApproximated += s.beams.escapes.size() - escapes;
  }
  return true;
}

}  // namespace

void accumulateFacet(GrooveScratch& s, size_t first, int64_t key, const Vec3d& normal,
                     int32_t material, double height, const Vec2d& seen, double rView,
                     const double* rLit,
                     int lightCount, double weight, size_t litStride) {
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
  const double add = rView * weight;
  if (add > fc.heightWeight || (add == fc.heightWeight && height < fc.height)) {
    fc.height = height;
    fc.heightWeight = add;
  }
  fc.rView += add;
  // A piece seen through a degenerate footprint (axes collinear to ~1e-300:
  // found by the fuzz target, cpp/fuzz/corpus/regress-seen-point-degenerate-
  // footprint) has no seen point: it adds nothing to the mean, and a facet
  // without any is seen through the centre.
  if (key >= 0 && add > 0 && std::isfinite(seen.x) && std::isfinite(seen.y)) {
    fc.seenSum += seen * add;
    fc.seenWeight += add;
  }
  for (int k = 0; k < lightCount; ++k)
    s.rLit[size_t(fc.litOffset + k)] += rLit[size_t(k) * litStride] * weight;
}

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

void sectionRatios(const UnifiedSection& sec, const SectionFrame& f, const GrooveQuery& q,
                   const EffectPlan& plan, GrooveScratch& s, GrooveCounters& counters,
                   FacetInterval* spans) {
  const int nf = sec.facetCount();
  counters.facets += uint64_t(nf);
  counters.maskingSweeps +=
      occlusionIntervals(sec, f.tView, plan.enabled(Effect::Masking), s.visible);
  s.ratios.resize(size_t(nf) * size_t(1 + q.lightCount));
  double* rView = s.ratios.data();
  facetRatios(sec, f.tView, s.visible.data(), nullptr, f.s0, f.s1, rView, f.weight);
  if (spans) facetSpans(sec, f.tView, s.visible.data(), nullptr, spans);
  for (int k = 0; k < q.lightCount; ++k) {
    double* rk = rView + size_t(nf) * size_t(k + 1);
    FacetInterval* sk = spans ? spans + size_t(nf) * size_t(k + 1) : nullptr;
    if (f.inside || !(q.L[k].z > 0)) {  // light below the surface: nothing to compute
      std::fill(rk, rk + nf, 0.0);
      if (sk) std::fill(sk, sk + nf, FacetInterval{});
      ++counters.lightsBelow;
      continue;
    }
    const double tL = projectionSlope(f.B0, q.L[k]);
    if (occlusionIntervals(sec, tL, plan.enabled(Effect::Shadowing), s.lit)) {
      ++counters.shadowSweeps;
      facetRatios(sec, f.tView, s.visible.data(), s.lit.data(), f.s0, f.s1, rk, f.weight);
      if (sk) facetSpans(sec, f.tView, s.visible.data(), s.lit.data(), sk);
    } else {
      std::copy(rView, rView + nf, rk);
      if (sk) std::copy(spans, spans + nf, sk);
    }
  }
}

namespace {

// The middle of the footprint's chord at x along B, {p : B . p = x} for p
// = a A1 + b A2 in the parallelogram |a|, |b| <= 1 (relative to F): where
// the rays that see a groove's section at x cross the footprint on
// average. The nearest point of the footprint for an x beyond it.
Vec2d chordMiddle(const GrooveQuery& q, const Vec2d& B, double x) {
  const double alpha = dot(q.A1, B), beta = dot(q.A2, B);
  // Parametrised by the coefficient whose axis crosses B less steeply
  // (a for |beta| >= |alpha|): the other follows, and stays in [-1, 1].
  const bool byA = std::abs(beta) >= std::abs(alpha);
  const double along = byA ? alpha : beta, across = byA ? beta : alpha;
  if (!(std::abs(across) > 0)) return {0, 0};
  double lo = -1, hi = 1;
  if (std::abs(along) > 0) {
    const double c0 = (x - std::abs(across)) / along, c1 = (x + std::abs(across)) / along;
    lo = std::min(c0, c1);
    hi = std::max(c0, c1);
  }
  const double c = std::clamp(0.5 * (std::max(lo, -1.0) + std::min(hi, 1.0)), -1.0, 1.0);
  const double other = std::clamp((x - c * along) / across, -1.0, 1.0);
  return byA ? q.A1 * c + q.A2 * other : q.A1 * other + q.A2 * c;
}

}  // namespace

bool addSectionFacet(const GrooveSurface& surf, const UnifiedSection& sec, int i,
                     const SectionFrame& f, int32_t profile, bool mirrored, const double* r,
                     size_t stride, const GrooveQuery& q, double weight, size_t first,
                     GrooveScratch& s, long copies, double pitch) {
  bool any = r[0] > 0;
  for (int k = 0; k < q.lightCount && !any; ++k) any = r[stride * size_t(k + 1)] > 0;
  if (!any) return false;
  // Facets that share normal and material (the same profile facet of
  // several parallel grooves, or every ground facet) are merged.
  int64_t key = -1;
  int32_t material = surf.surfaceMaterial;
  if (profile >= 0) {
    const int32_t facet = sec.sources[size_t(i)].facet;
    material = surf.facetMaterials[size_t(surf.profiles[size_t(profile)].firstFacet + facet)];
    key = (int64_t(profile) * 2 + (mirrored ? 1 : 0)) * (int64_t(1) << 32) + facet;
  }
  Vec3d normal = key < 0 ? Vec3d{0, 0, 1} : sectionNormal(sec, i, f.B0);
  if (f.inside) normal.z = -normal.z;  // back from the flipped section: facing the viewer below
  // Where the footprint sees the facet (s.visible: sectionRatios' masking):
  // its height, and the footprint point it is seen through, the middle of
  // the footprint's chord along the groove there. A periodic run's period
  // stands for `copies` copies `pitch` apart along B: the middle of those
  // inside S. Views from within the solid keep the hit's depth and centre.
  double height = 0;
  Vec2d seen = q.F;
  if (key >= 0 && !f.inside && q.facetHeights) {
    const Vec2d at = facetSeenPoint(sec, i, f.tView, s.visible[size_t(i)], f.s0, f.s1);
    height = at.y;
    double x = at.x;
    if (copies > 1 && pitch > 0) {
      const double last = double(copies - 1);
      const double lo = std::clamp(std::ceil((f.s0 - x) / pitch), 0.0, last);
      const double hi = std::clamp(std::floor((f.s1 - x) / pitch), lo, last);
      x += 0.5 * (lo + hi) * pitch;
    }
    seen = q.F + chordMiddle(q, f.B0, x);
  }
  accumulateFacet(s, first, key, normal, material, height, seen, r[0], r + stride, q.lightCount,
                  weight, stride);
  return true;
}

namespace {

// 6.2: parts that leave the surface in the same direction after the same
// number of bounces from one strip of the base plane (or, strip unknown,
// from the footprint) see the same scene: one scene ray for all of them.
// Strips that touch or overlap merge into their union. On a camera
// footprint (`byStrip`), whose escapes are all traced, parts of one
// direction from separate strips (through two grooves of the footprint)
// stay apart, as their rays meet the scene in different places (a beam
// through glass comes back to the grooves elsewhere in their period);
// deeper, where the integrator samples escapes, they merge into the strip
// spanning both (fewer, heavier escapes: less noise). Directions of one
// facet orientation reached along different chains, or through different
// grooves, agree only to rounding: sorted by direction, each run within
// 1e-12 of its first member takes that member's direction, and a run's
// recorded strips are sorted by place, as the union needs (sorted by the
// directions' bits alone they came in any order, and a strip merged into
// a later one lent the pair its own place and width: fig20's camera
// footprints sent what 4 walls refract from one of them). A deterministic
// order.
double stripLo(const BeamEscape& e) { return dot(e.at, e.across) - e.halfWidth; }
double stripHi(const BeamEscape& e) { return dot(e.at, e.across) + e.halfWidth; }

void mergeEscapes(std::vector<BeamEscape>& escapes, bool byStrip) {
  if (escapes.size() < 2) return;
  const auto byDirection = [](const BeamEscape& a, const BeamEscape& b) {
    if (a.depth != b.depth) return a.depth < b.depth;
    if (a.seesLights != b.seesLights) return a.seesLights < b.seesLights;
    if (a.dir.x != b.dir.x) return a.dir.x < b.dir.x;
    if (a.dir.y != b.dir.y) return a.dir.y < b.dir.y;
    return a.dir.z < b.dir.z;
  };
  const auto sameDirection = [](const BeamEscape& k, const BeamEscape& e) {
    const Vec3d d = e.dir - k.dir;
    return e.depth == k.depth && e.seesLights == k.seesLights &&
           dot(d, d) <= 1e-24 * dot(k.dir, k.dir);
  };
  const auto byPlace = [](const BeamEscape& a, const BeamEscape& b) {
    if ((a.halfWidth < 0) != (b.halfWidth < 0)) return a.halfWidth < 0;
    if (a.across.x != b.across.x) return a.across.x < b.across.x;
    if (a.across.y != b.across.y) return a.across.y < b.across.y;
    return stripLo(a) < stripLo(b);
  };
  std::sort(escapes.begin(), escapes.end(), byDirection);
  for (size_t first = 0; first < escapes.size();) {
    size_t end = first + 1;
    bool strips = escapes[first].halfWidth >= 0;
    for (; end < escapes.size() && sameDirection(escapes[first], escapes[end]); ++end) {
      escapes[end].dir = escapes[first].dir;
      strips = strips || escapes[end].halfWidth >= 0;
    }
    if (strips) std::sort(escapes.begin() + long(first), escapes.begin() + long(end), byPlace);
    first = end;
  }
  const auto parallel = [](const BeamEscape& k, const BeamEscape& e) {
    const Vec2d d = e.across - k.across;
    return k.halfWidth >= 0 && e.halfWidth >= 0 && dot(d, d) <= 1e-24;
  };
  const auto sameStrip = [&](const BeamEscape& k, const BeamEscape& e) {
    if (!byStrip) return true;
    if ((k.halfWidth < 0) || (e.halfWidth < 0)) return k.halfWidth < 0 && e.halfWidth < 0;
    return parallel(k, e) && stripLo(e) <= stripHi(k) + 1e-9 * (k.halfWidth + e.halfWidth);
  };
  size_t kept = 0;
  for (size_t i = 1; i < escapes.size(); ++i) {
    BeamEscape& k = escapes[kept];
    const BeamEscape& e = escapes[i];
    const bool sameRun = e.dir.x == k.dir.x && e.dir.y == k.dir.y && e.dir.z == k.dir.z;
    if (e.depth == k.depth && e.seesLights == k.seesLights && sameRun && sameStrip(k, e)) {
      if (parallel(k, e)) {  // the strip spanning both (sorted: k starts first)
        const double lo = stripLo(k), hi = std::max(stripHi(k), stripHi(e));
        k.at += k.across * (0.5 * (lo + hi) - dot(k.at, k.across));
        k.halfWidth = 0.5 * (hi - lo);
      } else {
        k.halfWidth = -1;  // strips across different groups: the footprint's
      }
      k.weight += e.weight;
      k.groundRoot = k.groundRoot && e.groundRoot;
    } else {
      escapes[++kept] = e;
    }
  }
  escapes.resize(kept + 1);
}

bool evaluate(const GrooveSurface& surf, const GrooveSettings& settings, const EffectPlan& plan,
              const GrooveQuery& q, GrooveScratch& s, GrooveCounters& counters);

}  // namespace

bool evaluateFootprint(const GrooveSurface& surf, const GrooveSettings& settings,
                       const EffectPlan& plan, const GrooveQuery& q, GrooveScratch& s,
                       GrooveCounters& counters) {
  bool any = evaluate(surf, settings, plan, q, s, counters);
  if (surf.domain.bounded() && !s.borderClipped && q.E.z >= 0) {
    // A footprint seen from above reaching past the UV border that the
    // polygon path did not clip (no groove's band crosses the border in it,
    // or none reached it: the plain ground; a view from within the solid,
    // section 6, is left unclipped as there): only its area's share over D
    // is the surface, the
    // rest sees the scene behind, all of it for a footprint wholly past the
    // border (a camera ray below a mesh's edge, render/notch_hit.h). What
    // it holds is taken as spread evenly over it (a pixel filter other than
    // the box weighs the share alike).
    const double inside = insideShare(surf.domain, q, s.domainPlanes, s.offSurfaceAt);
    if (inside < 1.0 - 1e-12) {
      if (!any) {
        if (inside > 0) addPlainGround(surf, settings, plan, s, q, inside, counters);
      } else {
        for (FacetContribution& f : s.facets) f.rView *= inside;
        for (double& r : s.rLit) r *= inside;
        for (BeamHit& h : s.beams.hits) h.ratio *= inside;
        for (double& r : s.beams.hitLit) r *= inside;
        for (BeamEscape& e : s.beams.escapes) e.weight = e.weight * inside;
      }
      s.offSurface = 1.0 - inside;
      any = true;
    }
  }
  mergeEscapes(s.beams.escapes, q.bounces == 0);
  return any;
}

namespace {

bool evaluate(const GrooveSurface& surf, const GrooveSettings& settings, const EffectPlan& plan,
              const GrooveQuery& q, GrooveScratch& s, GrooveCounters& counters) {
  ++counters.footprints;
  s.facets.clear();
  s.rLit.clear();
  s.beams.clear();
  s.offSurface = 0;
  s.offSurfaceAt = {0, 0};
  s.borderClipped = false;
  findGrooves(surf, plan, q, s, counters, settings.periodicRuns);
  if (s.found.empty() && !s.pastEnd)
    return evaluateBorderOnly(surf, settings, plan, q, 1.0, s, counters);
  ++counters.footprintsWithGrooves;
  for (const FoundGroove& g : s.found) counters.grooves += uint64_t(g.copies());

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
  return evaluateCells(surf, settings, plan, q, k, 1.0, s, counters);
}

}  // namespace

}  // namespace furrow
