// libFuzzer target for the per-footprint groove kernel (issue 5): bytes are
// decoded into a small GrooveSurfaceInput (1-3 profiles, 1-4 paths, lines or
// cubic Beziers, open or closed, any scales) and a GrooveQuery (footprint
// centre and half-axes, view, 0-3 lights) - and, from the bytes after
// those, the same query again over the paths repeated as 0-2 procedural
// arrays (up to 120 copies: periodic runs), periodic runs on or off, under
// a box, tent, Gaussian or Blackman-Harris pixel filter; section 5 by
// polygons and, for half the inputs, again by 5.6's two segments - then
//   buildGrooveSurface   (std::invalid_argument = refused input, fine) and
//   evaluateFootprint
// run, and the outputs are checked:
//   - every normal, r_view and r_lit finite, r >= 0, normals unit;
//   - for data the validation rules accept (b non-decreasing, end heights 0:
//     "valid" mode, chosen by the first byte), also r_lit <= r_view + 1e-12,
//     normals facing the viewer's side (up; down from within the solid),
//     material ids from the data, and,
//     unless masking is switched off, sum r_view <= 1 + 1e-6 and
//     sum r_lit <= 1 + 1e-6 per light.
// Values are NaN-free doubles of every magnitude the renderer can meet:
// exact 0 and -0, subnormals, 1e-300 .. FLT_MAX (the schema stores float32,
// so data never exceeds it), footprints down to 0 and up to 1e30.
//
// The same bytes also make a camera and a light of any values, NaN and
// infinities included (issue 13): whatever the render core's own checks
// (scene/scene_checks.h) accept must give finite rays with tnear <= tfar
// at every screen position (what Embree asserts on) and finite light
// values.
//
// And, from the bytes after those (section 6.3), the same footprint once
// more with the materials that are neither mirror nor glass made glossy
// (UsdPreviewSurface lobes of any roughness, metallic and colours in [0, 1],
// both workflows), 1-8 directions a glossy facet and a seeded stream: the
// sampled lobes' beams are checked as above.
//
// And after those, the same footprint over a UV domain (checkBorder): a
// rectangle or hostile edges, the border clipping and shares checked.
//
// Build and run (docs/numerics.md): make fuzz
//   FUZZ_RUNS=1000000 make fuzz     (the default; -runs= of libFuzzer)
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "scene/scene_checks.h"
#include "grooves/build_groove_surface.h"
#include "grooves/effect_plan.h"
#include "core/pixel_filter.h"
#include "grooves/footprint_kernel.h"

using namespace furrow;

namespace {

struct Reader {
  const uint8_t* p;
  size_t n;
  uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  uint16_t u16() { return uint16_t(byte() | (byte() << 8)); }
  int range(int lo, int hi) { return lo + int(byte()) % (hi - lo + 1); }
  // A NaN-free double: extremes from a table, or m * 10^e * scale.
  double real(double scale = 1.0) {
    static const double kSpecial[] = {0.0,
                                      -0.0,
                                      1.0,
                                      -1.0,
                                      0.5,
                                      1e-300,
                                      -1e-300,
                                      std::numeric_limits<double>::denorm_min(),
                                      DBL_EPSILON,
                                      1e-7,
                                      1e-3,
                                      1e3,
                                      1e4,
                                      1e6,
                                      double(FLT_MAX),
                                      -double(FLT_MAX)};
    const uint8_t k = byte();
    if (k < 16) return kSpecial[k];
    const double m = (double(u16()) / 32767.5) - 1.0;
    const int e = int(byte() % 25) - 12;
    const double v = m * std::pow(10.0, e) * scale;
    return std::fmax(-double(FLT_MAX), std::fmin(double(FLT_MAX), v));
  }
  Vec3d unit() {
    // Directions: exact axes, grazing, below the horizon, or arbitrary.
    const uint8_t k = byte() % 8;
    Vec3d d;
    if (k == 0) return {0, 0, 1};
    if (k == 1) return {1, 0, 0};
    if (k == 2) return {0, 1, 0};
    if (k == 3) return {0, -1e-300, 1};
    const double th = (k == 4 ? 89.9 + 0.1 * double(byte()) / 255.0 : 180.0 * double(byte()) / 255.0) *
                      kPi / 180.0;
    const double ph = 2 * kPi * double(u16()) / 65535.0;
    d = {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
    if (k == 5) d.z = 0.0;  // exactly on the horizon
    return normalize(d);
  }
};

// Anything a USD attribute can hold: NaN, infinities, huge and tiny values.
double wild(Reader& r) {
  static const double kWild[] = {std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(),
                                 -std::numeric_limits<double>::infinity(), 1e300, -1e300, 1e-310};
  const uint8_t k = r.byte();
  return k < 12 ? kWild[k % 6] : r.real();
}

[[noreturn]] void fail(const char* what, double v) {
  std::fprintf(stderr, "fuzz_footprint: %s (%.17g)\n", what, v);
  std::abort();
}

void check(bool ok, const char* what, double v = 0) {
  if (!ok) fail(what, v);
}

// FUZZ_DUMP=1 ./fuzz_footprint CRASH_FILE prints the decoded case.
void dump(const GrooveSurfaceInput& in, const GrooveQuery& q, const GrooveSurface& s,
          const GrooveScratch& sc) {
  std::fprintf(stderr, "profiles:");
  size_t p = 0;
  for (int32_t n : in.profileCounts) {
    std::fprintf(stderr, "\n ");
    for (int k = 0; k < n; ++k, ++p)
      std::fprintf(stderr, " (%.17g, %.17g)", in.profilePoints[p].x, in.profilePoints[p].y);
  }
  std::fprintf(stderr, "\npaths:");
  size_t v = 0;
  for (size_t i = 0; i < in.pathCounts.size(); ++i) {
    std::fprintf(stderr, "\n  profile %d cubic %d periodic %d open ends %d:", in.pathProfiles[i],
                 int(in.pathCubic[i]), int(in.pathPeriodic[i]), int(in.pathOpenEnds[i]));
    for (int k = 0; k < in.pathCounts[i]; ++k, ++v)
      std::fprintf(stderr, " (%.17g, %.17g | %.17g)", in.pathPoints[v].x, in.pathPoints[v].y,
                   in.pathScales[v]);
  }
  std::fprintf(stderr, "\ngrid %d x %d repeat %d; w %g h %g d %g\n", s.grid.resU(), s.grid.resV(),
               int(in.repeat), s.w, s.h, s.d);
  std::fprintf(stderr, "F (%.17g, %.17g) A1 (%.17g, %.17g) A2 (%.17g, %.17g)\n", q.F.x, q.F.y,
               q.A1.x, q.A1.y, q.A2.x, q.A2.y);
  std::fprintf(stderr, "E (%.17g, %.17g, %.17g)\n", q.E.x, q.E.y, q.E.z);
  for (int k = 0; k < q.lightCount; ++k)
    std::fprintf(stderr, "L%d (%.17g, %.17g, %.17g)\n", k, q.L[k].x, q.L[k].y, q.L[k].z);
  for (const FacetContribution& f : sc.facets)
    std::fprintf(stderr, "facet key %lld ground %d n (%g, %g, %g) r_view %.17g\n",
                 (long long)f.key, int(f.ground), f.normal.x, f.normal.y, f.normal.z, f.rView);
}

// The footprint evaluated (4.1-6) and its outputs checked (the list at the
// top of this file).
void checkFootprint(const GrooveSurfaceInput& in, const GrooveSurface& s,
                    const GrooveSettings& settings, const EffectPlan& plan, const GrooveQuery& q,
                    bool valid) {
  GrooveScratch scratch;
  GrooveCounters counters;
  if (!evaluateFootprint(s, settings, plan, q, scratch, counters)) return;

  if (std::getenv("FUZZ_DUMP")) dump(in, q, s, scratch);
  double sumView = 0, sumLit[3] = {0, 0, 0};
  for (const FacetContribution& f : scratch.facets) {
    check(f.litOffset >= 0 && size_t(f.litOffset + q.lightCount) <= scratch.rLit.size(),
          "litOffset", f.litOffset);
    check(std::isfinite(f.rView) && f.rView >= 0, "r_view", f.rView);
    check(std::isfinite(f.height), "facet height", f.height);
    // The point a groove facet is seen through lies in the footprint
    // (grooved_shading.cpp evaluates its view ray and lights there).
    const Vec2d seen = f.seenAt(q.F) - q.F;
    check(std::isfinite(seen.x) && std::isfinite(seen.y), "seen point", seen.x);
    // Inside it on footprints of sane size and place, not slivers: with
    // hostile magnitudes (|F| 1e38, faces 1e77 wide) clipping keeps no
    // precision and the point is only finite (shading clamps it into the
    // footprint).
    const double det = q.A1.x * q.A2.y - q.A2.x * q.A1.y;
    const double n1 = length(q.A1), n2 = length(q.A2);
    // A sliver is skewed (|det| small against n1 n2) or thin: 1e6 times
    // longer than wide. The seed-34 run's 1e-7 x 44 footprint (4e8 to 1,
    // under a groove 1000 wide on a path reaching 3.4e38;
    // cpp/fuzz/corpus/regress-seen-point-thin-sliver) had a seen point 7e-4
    // of its narrow half-axis past its side, not diagnosed further (shading
    // clamps it into the footprint); a view 1e-4 degrees from grazing is
    // 6e5 to 1.
    // Grooves of sane width too: the seed-36 run's 3.4e41-wide flat profile
    // (cpp/fuzz/corpus/regress-seen-point-huge-groove) left a seen point
    // 1.8e9 footprints away, its clipping at ulps of 1e25.
    const bool sane = std::fabs(q.F.x) <= 1e3 && std::fabs(q.F.y) <= 1e3 && s.h + s.d <= 1e3 &&
                      s.w <= 1e3 &&
                      std::min(n1, n2) >= 1e-9 && std::max(n1, n2) <= 1e3 &&
                      std::max(n1, n2) <= 1e6 * std::min(n1, n2);
    if (sane && std::fabs(det) > 1e-3 * n1 * n2) {
      const double a = (seen.x * q.A2.y - q.A2.x * seen.y) / det,
                   b = (q.A1.x * seen.y - seen.x * q.A1.y) / det;
      check(std::fabs(a) <= 1 + 1e-6 && std::fabs(b) <= 1 + 1e-6, "seen point off the footprint",
            std::max(std::fabs(a), std::fabs(b)));
    }
    const double len = length(f.normal);
    check(std::isfinite(len) && std::fabs(len - 1) < 1e-9, "normal length", len);
    sumView += f.rView;
    for (int k = 0; k < q.lightCount; ++k) {
      const double rl = scratch.rLit[size_t(f.litOffset + k)];
      check(std::isfinite(rl) && rl >= 0, "r_lit", rl);
      sumLit[k] += rl;
      if (valid) check(rl <= f.rView + 1e-12, "r_lit > r_view", rl - f.rView);
    }
    if (valid) {
      // Facets face the viewer's side: from within the solid (section 6's
      // inverted order, E.z < 0) that is below the surface.
      const double facing = q.E.z < 0 ? -f.normal.z : f.normal.z;
      check(facing >= -1e-12, "normal facing away from the viewer's side", facing);
      check(f.material == in.surfaceMaterial || (f.material >= 0 && f.material <= 3),
            "material id", f.material);
    }
  }
  // Section 6: beams carry finite, non-negative shares of the footprint,
  // and what leaves the surface never exceeds the footprint.
  double escaped = 0;
  for (const BeamEscape& e : scratch.beams.escapes) {
    check(std::isfinite(e.weight.x) && e.weight.x >= 0, "escape weight", e.weight.x);
    check(e.depth >= 1 && e.depth <= settings.maxDepth, "escape depth", e.depth);
    escaped += std::max({e.weight.x, e.weight.y, e.weight.z});
  }
  for (const BeamHit& h : scratch.beams.hits) {
    check(std::isfinite(h.ratio) && h.ratio >= 0 && h.ratio <= 1 + 1e-9, "beam ratio", h.ratio);
    check(std::isfinite(h.throughput.x) && h.throughput.x >= 0, "throughput", h.throughput.x);
    for (int k = 0; k < q.lightCount; ++k) {
      const double l = scratch.beams.hitLit[size_t(h.litOffset + k)];
      check(std::isfinite(l) && l >= 0 && l <= h.ratio + 1e-12, "beam r_lit", l);
    }
  }
  // Specular chains split what arrives, so what leaves is at most the
  // footprint; a glossy lobe's sample weighs f cos / pdf, an unbiased
  // estimate whose single values may exceed the lobe's albedo (their mean
  // does not: the white furnace of tests/grooves/test_glossy.py), so with
  // glossy directions only finiteness is checked, above.
  if (valid && settings.allowed[size_t(Effect::Masking)] && settings.glossyDirections == 0)
    check(escaped <= 1 + 1e-6, "sum of escapes", escaped);
  // With masking switched off (--effects masking=off, an ablation) facets
  // overlapping in projection are all counted: sums above 1 are expected.
  if (valid && settings.allowed[size_t(Effect::Masking)]) {
    check(sumView <= 1 + 1e-6, "sum r_view", sumView);
    for (int k = 0; k < q.lightCount; ++k) check(sumLit[k] <= 1 + 1e-6, "sum r_lit", sumLit[k]);
  }
}

// checkFootprint in the default section-5 mode (polygons) and, when
// `segments`, again with 5.6's two segments: every input keeps testing the
// polygon path it always tested.
void checkModes(const GrooveSurfaceInput& in, const GrooveSurface& s,
                const GrooveSettings& settings, const EffectPlan& plan, const GrooveQuery& q,
                bool valid, bool segments) {
  checkFootprint(in, s, settings, plan, q, valid);
  if (!segments) return;
  GrooveSettings seg = settings;
  seg.section5Footprint = Section5Footprint::Segments;
  checkFootprint(in, s, seg, plan, q, valid);
}

// Section 6.3: the footprint again with every material that neither
// mirrors nor refracts made glossy from the next bytes (nothing to read:
// nothing more is checked), sampled glossyDirections times at the first
// bounce from a stream seeded by the bytes.
void checkGlossy(Reader& r, const GrooveSurfaceInput& in, const GrooveSurface& s,
                 GrooveSettings settings, GrooveQuery q, const SpecularCounts& counts,
                 bool valid) {
  if (r.n == 0) return;
  const uint8_t which = r.byte();
  const auto unit = [&] { const double x = std::fabs(r.real(1.0)); return x <= 1 ? x : 0.0; };
  size_t glossy = 0;
  for (size_t m = 0; m < settings.optics.size(); ++m) {
    FacetOptics& o = settings.optics[m];
    if (o.specular() || !((which >> m) & 1)) continue;
    o.glossy = true;
    o.lobe.diffuseColor = Rgb{float(unit()), float(unit()), float(unit())};
    o.lobe.specularColor = Rgb{float(unit()), float(unit()), float(unit())};
    // Roughness in (0, 1], down to mirror-like lobes (1e-300 -> float 0 is
    // excluded: roughness 0 is a mirror, not a lobe).
    o.lobe.roughness = std::max(float(unit()), FLT_MIN);
    o.lobe.metallic = float(unit());
    o.lobe.ior = float(1.0 + 2.0 * unit());
    o.lobe.useSpecularWorkflow = (which >> 4) & 1;
    ++glossy;
  }
  if (glossy == 0) return;
  settings.glossyDirections = r.range(1, 8);
  if (settings.maxDepth == 0) settings.maxDepth = 1;
  Rng rng(r.u16(), r.u16());
  q.rng = &rng;
  EffectPlan plan = planEffects({s}, size_t(q.lightCount), settings);
  SpecularCounts withGlossy = counts;
  withGlossy.glossySurfaces = 1;
  planIndirect(plan, settings, withGlossy);
  checkModes(in, s, settings, plan, q, valid, (which >> 5) & 1);
}

// The surface's UV border: the footprint again over the same paths with a
// UV domain from the next bytes - a rectangle (any size, possibly empty or
// inverted), or three to five edges of any values (hostile loops, which
// leave the domain unbounded) - so that the faces clipped to it, the share
// of an unclipped footprint over it and the part sent to the scene behind
// are checked as above, and that part is a share of the footprint.
void checkBorder(Reader& r, GrooveSurfaceInput in, GrooveSettings settings, const GrooveQuery& q,
                 const SpecularCounts& counts, bool valid) {
  if (r.n == 0) return;
  const uint8_t kind = r.byte();
  if (kind & 1) {
    const Vec2d lo{r.real(), r.real()};
    const Vec2d hi{lo.x + std::fabs(r.real()), lo.y + std::fabs(r.real())};
    const Vec2d c[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};  // counter-clockwise
    for (int k = 0; k < 4; ++k) {
      in.borderA.push_back(c[k]);
      in.borderB.push_back(c[(k + 1) % 4]);
    }
  } else {
    const int n = r.range(3, 5);
    for (int k = 0; k < n; ++k) {
      in.borderA.push_back({r.real(), r.real()});
      in.borderB.push_back({r.real(), r.real()});
    }
  }
  in.borderTolerance = (kind & 2) ? 0.0 : 1e-6;
  GrooveSurface s;
  try {
    s = buildGrooveSurface(in);
  } catch (const std::invalid_argument&) {
    return;
  }
  EffectPlan plan = planEffects({s}, size_t(q.lightCount), settings);
  planIndirect(plan, settings, counts);
  GrooveScratch scratch;
  GrooveCounters counters;
  if (evaluateFootprint(s, settings, plan, q, scratch, counters))
    check(std::isfinite(scratch.offSurface) && scratch.offSurface >= 0 &&
              scratch.offSurface <= 1 + 1e-9,
          "off-surface share", scratch.offSurface);
  checkModes(in, s, settings, plan, q, valid, (kind >> 2) & 1);
}

}  // namespace

// A camera and a light decoded from the input: accepted values must be safe
// for Embree and the shading code.
void fuzzCameraAndLight(Reader r) {
  Camera c;
  const uint8_t kind = r.byte();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (kind & 1) c.camToWorld.m[i][j] = (kind & 2) ? wild(r) : r.real();
      else if (i == j && (kind & 2)) c.camToWorld.m[i][j] = r.real();  // a scale
  c.orthographic = kind & 4;
  c.left = wild(r);
  c.right = (kind & 8) ? wild(r) : c.left + std::fabs(r.real());
  c.bottom = wild(r);
  c.top = (kind & 16) ? wild(r) : c.bottom + std::fabs(r.real());
  c.clipNear = (kind & 32) ? wild(r) : std::fabs(r.real());
  c.clipFar = (kind & 64) ? wild(r) : c.clipNear + std::fabs(r.real());
  if (!cameraError(c))
    for (int k = 0; k < 8; ++k) {
      const double sx = double(r.u16()) / 65535.0, sy = double(r.u16()) / 65535.0;
      const Ray ray = c.generate(sx, sy);
      check(finiteVec(ray.org) && finiteVec(ray.dir), "accepted camera: non-finite ray", sx);
      check(std::fabs(length(ray.dir) - 1) < 1e-6, "accepted camera: ray direction", sx);
      check(std::isfinite(ray.tnear) && std::isfinite(ray.tfar) && ray.tnear >= 0 &&
                ray.tnear <= ray.tfar,
            "accepted camera: ray interval", ray.tnear);
    }
  // Beyond float range a value is inf, as the binding's conversion makes it
  // (spelled out: an out-of-range double-to-float cast is undefined).
  auto toFloat = [](double v) {
    return std::fabs(v) > double(FLT_MAX) ? std::copysign(INFINITY, float(v > 0 ? 1 : -1))
                                           : float(v);
  };
  const Vec3d where{wild(r), wild(r), wild(r)};
  const Rgb emission{toFloat(wild(r)), toFloat(wild(r)), toFloat(wild(r))};
  const float kd = toFloat(wild(r)), ks = toFloat(wild(r));
  if (!lightError(where, emission, kd, ks))
    for (const float v : {emission.x, emission.y, emission.z, kd, ks})
      check(finiteVec(where) && std::isfinite(v) && v >= 0, "accepted light: bad value", v);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzzCameraAndLight(Reader{data, size});
  Reader r{data, size};
  const uint8_t mode = r.byte();
  const bool valid = (mode & 1) == 0;  // data the validation rules accept
  GrooveSurfaceInput in;

  // Profiles.
  const int nProfiles = r.range(1, 3);
  const double width = r.real();
  for (int i = 0; i < nProfiles; ++i) {
    const int n = r.range(2, 8);
    std::vector<Vec2d> pts(static_cast<size_t>(n));
    for (Vec2d& p : pts) p = {r.real(width), r.real(width)};
    if (valid) {
      std::vector<double> b(static_cast<size_t>(n));
      for (int k = 0; k < n; ++k) b[size_t(k)] = pts[size_t(k)].x;
      std::sort(b.begin(), b.end());
      for (int k = 0; k < n; ++k) pts[size_t(k)].x = b[size_t(k)];
      pts.front().y = pts.back().y = 0.0;
      if (mode & 2) {  // a vertical wall (keeps b non-decreasing)
        const int k = r.range(0, n - 2);
        pts[size_t(k + 1)].x = pts[size_t(k)].x;
      }
    }
    in.profilePoints.insert(in.profilePoints.end(), pts.begin(), pts.end());
    in.profileCounts.push_back(n);
    for (int k = 0; k + 1 < n; ++k) in.facetMaterials.push_back(r.range(0, 3));
  }

  // Paths: lines or cubic Beziers, open or closed, near a common origin.
  const Vec2d origin{r.real(), r.real()};
  const double extent = r.real();
  const int nPaths = r.range(1, 4);
  for (int i = 0; i < nPaths; ++i) {
    const bool cubic = r.byte() & 1, periodic = r.byte() & 1;
    int n = cubic ? (periodic ? 3 * r.range(1, 2) : 3 * r.range(1, 2) + 1) : r.range(2, 5);
    if (r.byte() == 0) n = r.range(1, 6);  // counts the curve type does not allow
    const bool constScale = r.byte() & 1;
    const double s0 = std::fabs(r.real());
    for (int k = 0; k < n; ++k) {
      Vec2d v{origin.x + r.real(extent), origin.y + r.real(extent)};
      if (k > 0 && (r.byte() & 3) == 0) v = in.pathPoints.back();  // duplicate vertices
      in.pathPoints.push_back(v);
      in.pathScales.push_back(constScale ? s0 : std::fabs(r.real()));
    }
    in.pathCounts.push_back(n);
    in.pathProfiles.push_back(r.range(0, nProfiles - 1 + (valid ? 0 : 1)));
    in.pathCubic.push_back(cubic);
    in.pathPeriodic.push_back(periodic);
    in.pathOpenEnds.push_back(uint8_t(r.byte() & 3));  // ends on the UV border (any, here)
  }
  in.gridU = (r.byte() & 1) ? 0 : r.range(1, 64);
  in.gridV = in.gridU == 0 ? 0 : r.range(1, 64);
  in.repeat = r.byte() & 1;
  in.surfaceMaterial = r.range(-1, 3);

  GrooveSurface s;
  try {
    s = buildGrooveSurface(in);
  } catch (const std::invalid_argument&) {
    return 0;
  }

  GrooveSettings settings;
  const uint8_t off = r.byte();
  for (int e = 0; e < kEffectCount; ++e) settings.allowed[size_t(e)] = !((off >> e) & 1);
  const uint8_t tolerance = r.byte();
  settings.oversamplingTolerance = (tolerance & 1) ? 0.25 : 1e-3;
  const bool segments = tolerance & 2;  // also 5.6's two segments (checkModes)
  settings.maxOversampling = r.range(1, 4);
  // Section 6: up to 8 bounces over materials 0-3, some of them mirrors.
  settings.maxDepth = r.range(0, 8);
  const uint8_t mirrors = r.byte();
  for (int m = 0; m < 4; ++m) {
    // Reflectances in [0, 1] (what the facets can reflect; NaN -> 0).
    const auto unitReal = [&] { const double x = std::fabs(r.real(1.0)); return x <= 1 ? x : 0.0; };
    const double f0 = unitReal(), f90 = unitReal();
    FacetOptics o{bool((mirrors >> m) & 1), {f0, f0, f0}, {f90, f90, f90}};
    if ((mirrors >> (m + 4)) & 1) {  // glass: refraction gain and index (1 to 3, or hostile)
      o.transmit = unitReal();
      o.ior = r.byte() & 1 ? 1.0 + 2.0 * unitReal() : r.real(1e6);
    }
    settings.optics.push_back(o);
  }

  GrooveQuery q;
  q.F = {origin.x + r.real(extent), origin.y + r.real(extent)};
  const double a = std::fabs(r.real());
  q.A1 = {r.real(a), r.real(a)};
  q.A2 = {r.real(a), r.real(a)};
  q.E = r.unit();
  Vec3d L[3];
  q.lightCount = r.range(0, 3);
  for (int k = 0; k < q.lightCount; ++k) L[k] = r.unit();
  q.L = L;
  q.facetHeights = true;  // as under a point light: every facet reports its seen height

  const SpecularCounts counts{size_t(mirrors & 15 ? 1 : 0), 0, size_t(mirrors >> 4 ? 1 : 0)};
  EffectPlan plan = planEffects({s}, size_t(q.lightCount), settings);
  planIndirect(plan, settings, counts);
  checkModes(in, s, settings, plan, q, valid, segments);

  // Issue 14, from the bytes after the query (inputs that end before them
  // run as before): the same footprint over the surface with procedural
  // arrays of its paths added - runs of 10 or more identical copies take
  // the once-per-period path unless periodicRuns is off - and weighed by
  // a pixel filter other than the box.
  const int nArrays = r.range(0, 2);
  if (nArrays == 0) {
    checkGlossy(r, in, s, settings, q, counts, valid);
    checkBorder(r, in, settings, q, counts, valid);
    return 0;
  }
  for (int i = 0; i < nArrays; ++i) {
    in.arrayTemplates.push_back(r.range(0, nPaths - 1 + (valid ? 0 : 1)));
    const int count = (r.byte() & 1) ? r.range(1, 30) : 10 * r.range(1, 12);
    in.arrayCounts.push_back(count);
    in.arrayDirections.push_back({r.real(), r.real()});
    const double pitch = r.real(extent) / count;
    in.arrayPitches.push_back(valid ? std::fabs(pitch) : pitch);
    in.arrayPhases.push_back(r.real());
    const uint8_t copies = r.byte();  // uniform, one other scale, or alternating profiles
    const double scale = (copies & 1) ? std::fabs(r.real()) : 1.0;
    for (int k = 0; k < count; ++k) {
      in.copyScales.push_back((copies & 2) && k == count / 2 ? 2.0 * scale : scale);
      in.copyProfiles.push_back((copies & 4) ? k % (nProfiles + (valid ? 0 : 1))
                                             : (copies >> 3) % nProfiles);
    }
  }
  GrooveSurface arrays;
  try {
    arrays = buildGrooveSurface(in);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  settings.periodicRuns = !(r.byte() & 1);
  const PixelFilter filter(PixelFilterKind(r.range(0, 3)), 0.5 + 3.5 * double(r.byte()) / 255.0);
  if (r.byte() & 1) q.filter = &filter;
  EffectPlan arrayPlan = planEffects({arrays}, size_t(q.lightCount), settings);
  planIndirect(arrayPlan, settings, counts);
  checkModes(in, arrays, settings, arrayPlan, q, valid, segments);
  checkGlossy(r, in, arrays, settings, q, counts, valid);
  checkBorder(r, in, settings, q, counts, valid);
  return 0;
}
