// A periodic run in one footprint (periodic_run.h). In b order the run's
// copies that can affect S (placeGroup's rule) are j = 0 .. N-1 at b =
// cLeft + j P. Occlusion reaches at most `reach` along B (4.3: a point
// hides only points within (h + d) |tan| of it), so copy j's facets, and
// the ground after it up to the next copy's start (its period), see the
// same section around them as every other copy at least m periods from
// both ends, m P > reach + one period's span: those interior copies have
// the same visible and lit parts, shifted by P. One section of copies 0 ..
// 2m gives the left end (copies 0 .. m-1 and the ground before) and the
// interior period m, whose parts are weighed over the N - 2m shifts in
// closed form (periodicMeasure); one of copies N-2m .. N-1 gives the right
// end. Cost: two sections of ~2m copies, whatever N is.
#include "grooves/periodic_run.h"

#include <algorithm>
#include <cmath>

namespace furrow {

namespace {

// Section 6 traces beams facet by facet: a run whose ground or profile
// has a specular (or sampled glossy) facet keeps the copy-by-copy path when
// indirect light is on.
bool anySpecular(const GrooveSurface& surf, const GrooveSettings& settings,
                 const GrooveProfileData& pr) {
  const auto specular = [&](int32_t material) {
    const FacetOptics* o = settings.opticsOf(material);
    return o && o->scatters();
  };
  if (specular(surf.surfaceMaterial)) return true;
  for (int k = 0; k + 1 < pr.pointCount; ++k)
    if (specular(surf.facetMaterials[size_t(pr.firstFacet + k)])) return true;
  return false;
}

}  // namespace

bool evaluatePeriodicRun(const GrooveSurface& surf, const GrooveSettings& settings,
                         const EffectPlan& plan, const GrooveQuery& q, const SectionFrame& f,
                         double weight, GrooveScratch& s, GrooveCounters& counters,
                         double& coverage) {
  // periodicMeasure sums the box filter's weight (uniform or trapezoid)
  // over the interior shifts in closed form; other pixel filters are
  // weighed copy by copy.
  if (f.inside || (f.weight && f.weight->filter)) return false;
  const FoundGroove run = s.found[size_t(s.group[0])];
  const GrooveArray& a = surf.arrays[size_t(run.array)];
  const GrooveProfileData& pr = surf.profiles[size_t(run.profile)];
  if ((plan.enabled(Effect::Indirect) || plan.enabled(Effect::GlossyIndirect)) &&
      anySpecular(surf, settings, pr))
    return false;
  const double scale = run.at.scale;
  const double step = a.pitch * dot(a.dir, f.B0);  // along B, from copy k to copy k + 1
  const double P = std::abs(step);
  if (!(scale > 0) || !(P > 0)) return false;
  // The run in b order: the nearest copy is jr of 0 .. total - 1.
  const double total = double(run.copies());
  const double jr = step > 0 ? run.before : run.after;
  const double cr = dot(f.B0, run.at.P - (q.F - run.shift));  // its b, as placeGroup's
  const double e0 = scale * pr.bMin, e1 = scale * pr.bMax;
  // The copies that can affect S: right end >= s0 - reach, left <= s1 + reach.
  const double jLo = std::max(0.0, jr + std::clamp(std::ceil((f.s0 - f.reach - e1 - cr) / P),
                                                    -total, total));
  const double jHi = std::min(total - 1, jr + std::clamp(std::floor((f.s1 + f.reach - e0 - cr) / P),
                                                        -total, total));
  const double mD = std::floor((f.reach + std::max(e1 - e0, P)) / P) + 1;
  if (!(4 * mD + 2 <= jHi - jLo + 1)) return false;  // too few copies for it to pay
  const long N = long(jHi - jLo) + 1, m = long(mD);
  const double cLeft = cr + (jLo - jr) * P;
  const int np = pr.pointCount;
  const Vec2d* profile = &surf.profilePoints[size_t(pr.firstPoint)];

  // The section of copies j0 .. j1 on the ground [bMin, bMax] widened to them.
  const auto build = [&](long j0, long j1, double bMin, double bMax) {
    const size_t n = size_t(j1 - j0 + 1);
    s.placedPoints.resize(n * size_t(np));
    s.placed.resize(n);
    for (size_t j = 0; j < n; ++j) {
      const double c = cLeft + double(j0 + long(j)) * P;
      Vec2d* out = &s.placedPoints[j * size_t(np)];
      for (int k = 0; k < np; ++k) out[k] = {c + scale * profile[k].x, scale * profile[k].y};
      PlacedProfile& pp = s.placed[j];
      pp.points = out;
      pp.count = np;
      pp.groove = int32_t(j);
      pp.mirrored = false;
    }
    unifySection(s.placed.data(), int(n), std::min(bMin, cLeft + double(j0) * P + e0),
                 std::max(bMax, cLeft + double(j1) * P + e1), s.section);
  };
  // The copy whose period holds facet i of a section of copies from j0: a
  // profile's facet is its copy's, the ground after a copy up to the next
  // one is that copy's (-1 before copy 0; N - 1 or N after the last).
  const auto owner = [&](int i, long j0) {
    const FacetSource src = s.section.sources[size_t(i)];
    if (src.groove >= 0) return j0 + long(src.groove);
    const double mid = 0.5 * (s.section.points[size_t(i)].x + s.section.points[size_t(i) + 1].x);
    return long(std::clamp(std::floor((mid - (cLeft + e0)) / P), -1.0, double(N)));
  };
  const size_t first = s.facets.size();
  const auto add = [&](int i, const double* r, size_t stride, long copies = 1) {
    const bool groove = s.section.sources[size_t(i)].groove >= 0;
    if (addSectionFacet(surf, s.section, i, f, groove ? run.profile : -1, false, r, stride, q,
                        weight, first, s, copies, P) &&
        groove)
      coverage += r[0];
  };

  // The left end and the interior period m.
  build(0, 2 * m, f.s0, f.s1);
  size_t nf = size_t(s.section.facetCount());
  s.spans.resize(nf * size_t(1 + q.lightCount));
  sectionRatios(s.section, f, q, plan, s, counters, s.spans.data());
  const long interior = N - 2 * m;
  double period[1 + kMaxKernelLights];
  for (int i = 0; i < int(nf); ++i) {
    const long o = owner(i, 0);
    if (o < m) {
      add(i, s.ratios.data() + i, nf);
    } else if (o == m) {
      for (int k = 0; k <= q.lightCount; ++k)
        period[k] = periodicMeasure(s.spans[nf * size_t(k) + size_t(i)], P, interior, f.s0, f.s1,
                                    f.weight);
      add(i, period, 1, interior);
    }
  }
  // The right end.
  build(N - 2 * m, N - 1, f.s0, f.s1);
  nf = size_t(s.section.facetCount());
  sectionRatios(s.section, f, q, plan, s, counters, nullptr);
  for (int i = 0; i < int(nf); ++i)
    if (owner(i, N - 2 * m) >= N - m) add(i, s.ratios.data() + i, nf);
  ++counters.periodicRuns;
  counters.periodicCopies += uint64_t(interior);
  return true;
}

}  // namespace furrow
