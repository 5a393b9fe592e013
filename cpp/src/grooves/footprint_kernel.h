// The per-footprint groove evaluation (paper section 4, steps 1-2c): find
// grooves (4.1), clip the footprint to the unified cross-section (4.2),
// subtract masking and shadowing (4.3) and return each facet's ratio and
// groove-space normal for the facet contribution (4.4). A pure function of
// its inputs on small structs; all storage is the caller's reusable scratch,
// so it is thread-safe and allocation-free once the scratch has grown.
#pragma once
#include <vector>

#include "grooves/cross_section.h"
#include "grooves/effects.h"
#include "grooves/groove_data.h"
#include "grooves/intersections.h"
#include "grooves/path_geometry.h"
#include "grooves/section_kernel.h"
#include "grooves/specular_beams.h"

namespace furrow {

constexpr int kMaxKernelLights = 64;

// Grooves whose tangents differ by less than ~1.1 degrees at their nearest
// points share one cross-section plane (4.2): concentric or gently diverging
// paths are parallel within a footprint; others cross (5.1).
constexpr double kParallelSin = 0.02;

struct GrooveQuery {
  Vec2d F;         // footprint centre, UV
  Vec2d A1, A2;    // footprint half-axes, UV (the paper's A1, A2)
  Vec3d E;         // unit, towards the viewer, texture space (U, V, W)
  const Vec3d* L = nullptr;  // unit, towards each light, texture space
  int lightCount = 0;
  // Texture space's metric, for reflected directions (section 6); null:
  // orthonormal.
  const TextureMetric* metric = nullptr;
  int bounces = 0;  // specular bounces before this footprint (section 6's budget)
  // The pixel filter weighing the footprint, its support spanned by A1, A2
  // (grooves/filtered_measure.h); null: the box (a uniform footprint).
  const PixelFilter* filter = nullptr;
  // Whether facets report the height they are seen at (FacetContribution::
  // height): only lights at a finite distance use it.
  bool facetHeights = false;
  // Section 6.3: the pixel's random stream glossy lobes are sampled from
  // (null: glossy facets reflect nothing but their lights).
  Rng* rng = nullptr;
};

// One facet's share of the footprint: r_view with masking only (for
// emission), r_lit[k] also lit by light k; the normal in texture space.
struct FacetContribution {
  Vec3d normal;
  int32_t material = -1;
  double rView = 0;
  int32_t litOffset = 0;  // into GrooveScratch::rLit, lightCount entries
  bool ground = false;    // the base surface between / around grooves
  int64_t key = -1;       // merge key: -1 ground, else (profile, mirrored, facet)
  // Texture-space height w where a light at a finite distance is evaluated
  // for the facet (grooved_shading.cpp): that of its piece with the largest
  // weighted r_view (0 on the ground). Merged pieces differ in height only by
  // their grooves' scales; the largest, unlike a mean, does not depend on the
  // order the pieces come in (an array and its explicit copies render alike).
  double height = 0, heightWeight = 0;
  // Where in the footprint the facet is seen (4.4 evaluated per facet, not
  // per footprint): the r_view-weighted mean, over its pieces, of the UV
  // point where the view rays that see each piece cross the surface's
  // plane. A groove crossing an elongated footprint off its centre is seen
  // along rays, and lit from points, half a pixel away from the centre's
  // (grooved_shading.cpp). Not kept on the ground (seenWeight 0): shading
  // sees it through the rest of the footprint.
  Vec2d seenSum;
  double seenWeight = 0;
  Vec2d seenAt(const Vec2d& centre) const {
    // A quotient, not a reciprocal: a subnormal weight's reciprocal is inf.
    return seenWeight > 0 ? Vec2d{seenSum.x / seenWeight, seenSum.y / seenWeight} : centre;
  }
};

struct FoundGroove {
  int32_t path = -1;    // path id (an array copy's: GrooveSurface::pathCount() + copy)
  int32_t profile = 0;  // its profile
  Vec2d shift;     // UV translation of the path's piece: repeat tile plus array offset
  PathPoint at;    // nearest point, tangent, scale (an array copy's scale included)
  // A periodic run (a uniform array's copies meeting the footprint, F
  // inside every copy's segment): this entry stands for the copies
  // `before` below to `after` above its own, copy k + 1 being copy k
  // shifted by the array's pitch along its direction. path, shift and at
  // are those of the run's copy nearest to F, as the per-copy entries
  // would have them (expandRun writes those). One entry: 4.1 costs the
  // same for ten copies or a thousand.
  int32_t array = -1;  // the run's array, -1: not a run
  int32_t before = 0, after = 0;
  Vec2d tile;          // the run's repeat tile
  int32_t copies() const { return 1 + before + after; }
};

struct GrooveScratch {
  // outputs
  std::vector<FacetContribution> facets;
  std::vector<double> rLit;
  BeamOutputs beams;  // section 6: facets seen after bounces, parts leaving the surface
  // The share of the footprint that sees no facet: where it reaches past
  // the surface's UV border (off the surface, or through an open notch),
  // 1 - sum r_i of the polygon path; the caller sends it to the scene
  // behind (docs/grooves.md, "The surface's UV border"). 0 elsewhere.
  double offSurface = 0;
  // Where the part off the surface crosses the surface's plane: its
  // centroid's UV offset from the footprint centre (0: the centre), for
  // the ray that goes on from there.
  Vec2d offSurfaceAt;
  // Some part of the footprint took the polygon path clipped to the UV
  // border (offSurface is then its own); else evaluateFootprint cuts the
  // footprint to the border by its area's share.
  bool borderClipped = false;
  // Of a border footprint, the share that sees a face from behind through
  // the border's cut (dark: neither a facet nor off the surface).
  double backSeen = 0;
  // internal, reused between footprints
  std::vector<FoundGroove> found;
  // The footprint centre lies beyond an end of a piece (a path end or a
  // polyline joint) whose end point is in the 4.1 box: section 4 drops that
  // piece, section 5 may render it.
  bool pastEnd = false;
  std::vector<uint32_t> pathStamp;
  std::vector<int32_t> pathSlot;
  uint32_t stamp = 0;
  std::vector<Vec2d> placedPoints;
  std::vector<PlacedProfile> placed;
  std::vector<int32_t> placedGroove;
  std::vector<int32_t> group;
  std::vector<char> grouped;
  UnifiedSection section;
  std::vector<FacetInterval> visible, lit;
  std::vector<double> ratios;
  std::vector<FacetInterval> spans;  // a periodic run's period, before the clip to S
  IntersectionScratch section5;
  std::vector<HalfPlane> domainPlanes;  // the UV domain relative to the footprint centre
  // Section 6 on a cross-section: each facet's material and whether it is
  // ground, every light's lit intervals (light-major), the beam stack.
  std::vector<int32_t> sectionMaterial;
  std::vector<char> sectionGround;
  std::vector<FacetInterval> litAll;
  BeamWork beamWork;
  std::vector<FoundGroove> wideFound;  // the grooves of a widened section
};

// Adds one facet's ratios (r_view, and r_lit per light) times `weight` to
// the contributions from index `first` on, merged with an earlier one of
// the same key and normal so that the BRDF is evaluated once per distinct
// facet (4.4). Used by the segment (4.2) and the polygon (5.5) paths.
// height: the piece's mean texture-space height (FacetContribution::height);
// seen: the UV point it is seen through (FacetContribution::seenSum).
void accumulateFacet(GrooveScratch& s, size_t first, int64_t key, const Vec3d& normal,
                     int32_t material, double height, const Vec2d& seen, double rView,
                     const double* rLit,
                     int lightCount, double weight, size_t litStride = 1);

// Returns false when no groove affects the footprint (the caller shades
// the base surface). Otherwise scratch.facets / scratch.rLit hold every
// facet contribution, sub-footprint weights included.
bool evaluateFootprint(const GrooveSurface& surface, const GrooveSettings& settings,
                       const EffectPlan& plan, const GrooveQuery& q, GrooveScratch& scratch,
                       GrooveCounters& counters);

// 4.1 on its own (exposed for tests): grooves whose enlarged box meets the
// footprint, one per path, nearest point first found. With runs, a uniform
// array's copies come as periodic runs (FoundGroove::array), else one
// entry per copy.
void findGrooves(const GrooveSurface& surface, const EffectPlan& plan, const GrooveQuery& q,
                 GrooveScratch& scratch, GrooveCounters& counters, bool runs = false);

// The copies of run s.found[index] appended to s.found one entry each, as
// findGrooves without runs finds them (the same nearest points, scales
// and shifts, to the bit).
void expandRun(const GrooveSurface& surface, const GrooveQuery& q, size_t index,
               GrooveScratch& s);

}  // namespace furrow
