// Paper section 6.1 on a segment footprint (parallel grooves): the recursive
// beam algorithm on a unified cross-section. A beam is the part of one facet
// that an earlier step saw (the footprint's visible portion, or what an
// earlier beam hit), travelling in one direction; every ray of it is
// parallel, so in the (b, w) plane the beam splits exactly where projected
// facet ends fall, into sub-beams that hit one facet each (or leave the
// surface: section 6.2, a scene ray). Pure functions on the caller's
// scratch, no allocation once it has grown.
#pragma once
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "grooves/cross_section.h"
#include "grooves/effects.h"
#include "grooves/facet_optics.h"
#include "grooves/section_kernel.h"

namespace furrow {

// A facet seen along a beam after `depth` specular bounces: shaded by the
// caller with the direct lights (its r_lit) times the chain's throughput.
struct BeamHit {
  Vec3d normal;      // texture space (a covector, as the facets' normals)
  Vec3d wo;          // towards the previous bounce, texture space
  Vec3d throughput;  // product of the Fresnel reflectances along the chain
  double ratio = 0;  // footprint measure of the beam's part on this facet (masking only)
  int32_t material = -1;
  int32_t litOffset = 0;  // into BeamOutputs::hitLit, lightCount entries
  int32_t depth = 0;
  bool ground = false;
  bool groundRoot = false;  // the chain started on a ground facet (6.2 compositing)
};

// A part of the footprint whose chain leaves the grooved surface (6.2): the
// caller traces a scene ray in `dir` and adds weight x its radiance.
struct BeamEscape {
  Vec3d dir;     // texture space, away from the surface
  Vec3d weight;  // throughput x footprint measure
  int32_t depth = 0;  // specular bounces already made
  bool groundRoot = false;
  // The last bounce was specular: the scene ray sees the lights it meets.
  // After a glossy one (6.3) it does not: the facet's light samples
  // already count the light reaching it directly.
  bool seesLights = true;
  // Where the part's rays cross the base plane (6.2): the UV centre `at` of
  // a strip of half-width `halfWidth` along the unit UV direction `across`
  // (the section's B0), as long along the grooves as the footprint. A
  // negative halfWidth: not known, or not recorded (SectionOptics::strips):
  // the whole footprint's, from its centre.
  // The scene ray leaves from there with a footprint of that strip: what a
  // beam through glass meets after a bounce off the slab's far face depends
  // on where in the groove period it went in.
  Vec2d at;
  Vec2d across;
  double halfWidth = -1;
};

struct BeamOutputs {
  std::vector<BeamHit> hits;
  std::vector<double> hitLit;
  std::vector<BeamEscape> escapes;
  void clear() {
    hits.clear();
    hitLit.clear();
    escapes.clear();
  }
};

// One section's facets as the beams see them.
struct SectionOptics {
  const UnifiedSection* section = nullptr;
  Vec2d B0;                         // the section plane's binormal (UV)
  const int32_t* material = nullptr;  // core material per facet
  const char* ground = nullptr;       // per facet: a ground facet
  const FacetInterval* lit = nullptr; // lit[k * facets + j]: facet j under light k
  const Vec3d* L = nullptr;           // towards each light, texture space
  int lightCount = 0;
  int32_t groundMaterial = -1;
  // The footprint's measure on the primary base line: S = [s0, s1] and the
  // box filter's trapezoid (facetRatios' weighting), or null: uniform.
  double s0 = 0, s1 = 0;
  const FootprintWeight* weight = nullptr;
  // The surface's highest peak h: a ray that leaves the section's b-range
  // below it may meet a protrusion the section does not hold.
  double top = 0;
  double bottom = 0;  // the deepest point -d (<= 0)
  Vec2d F;           // the section's origin b = 0: the footprint centre (UV)
  // Whether escapes record their strip (BeamEscape::at): with transmission
  // on, where a beam into the solid comes back to the grooves depends on it;
  // without, escapes keep the footprint (images as before strips).
  bool strips = false;
};

struct BeamWork {
  struct Beam {
    int32_t facet;
    double u0, u1;        // the part of the facet, facet parameter
    double alpha, beta;   // primary base-line x = alpha u + beta
    Vec3d dir;            // travelling direction, texture space
    Vec3d throughput;
    int32_t depth;
    bool groundRoot;
    bool seesLights;  // BeamEscape::seesLights
  };
  std::vector<Beam> stack;
  std::vector<double> perp;    // per section point: its coordinate across the beam
  std::vector<double> breaks;
  struct Piece {
    double x0, x1;
    int32_t facet;  // -1: leaves the surface, -2: flat ground beyond the section
  };
  std::vector<Piece> pieces;
  // The largest |b| (from the footprint centre) that some ray needed beyond
  // the section's range (0: the section held everything the beams met);
  // the caller may widen the section and trace again.
  double reachNeeded = 0;
};

// How a footprint's beams sample glossy lobes (section 6.3): `first`
// directions at the chain's first bounce (groove:glossyDirections for a
// camera footprint), one at each later bounce, drawn from rng (null: glossy
// facets send nothing).
struct GlossySampling {
  Rng* rng = nullptr;
  int first = 0;
};

// Starts the beams that facet `facet` reflects and refracts (or, glossy,
// samples) over its part [u0, u1] seen from E (towards the viewer), whose
// primary base-line position is x = alpha u + beta, scaled by `weight`;
// follows them and every sub-beam up to `budget` bounces, appending hits and
// escapes to `out`.
void scatterFromFacet(const SectionOptics& so, const GrooveSettings& settings,
                      const TextureMetric& metric, int budget, const GlossySampling& glossy,
                      int facet, double u0, double u1, double alpha, double beta, const Vec3d& E,
                      double weight, bool groundRoot, BeamOutputs& out, BeamWork& work,
                      GrooveCounters& counters);

// The measure of the primary base-line range [x0, x1] (either order):
// its part inside S, weighed as facetRatios weighs it.
double footprintMeasure(const SectionOptics& so, double x0, double x1);

}  // namespace furrow
