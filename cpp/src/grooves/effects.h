// Effect selection: "simulate only the effects a scene calls for". Each
// effect is decided once per render from the scene (EffectPlan) and then
// per footprint inside the kernel; the counters prove what work was done.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "grooves/facet_optics.h"

namespace furrow {

enum class Effect : int {
  Masking,        // 4.3, facets hidden from the viewer by other facets
  Shadowing,      // 4.3, facets hidden from a light by other facets
  Peaks,          // 4.1, box enlargement for protruding profiles (w > 0)
  Intersections,  // 5, non-parallel grooves in one footprint
  Ends,           // 5, path end points in a footprint
  Oversampling,   // 4.2, k x k sub-footprints for curved paths / varying scale
  Indirect,       // 6, specular inter-reflections on the same surface
  Transmission,   // 6, specular transmission through facets
  GlossyIndirect, // 6.3, directions sampled from glossy lobes (groove:glossyDirections)
  Count
};
constexpr int kEffectCount = int(Effect::Count);
const char* effectName(Effect e);
bool effectFromName(const std::string& name, Effect& out);

// What the renderer will do for each effect in this render, and why.
struct EffectPlan {
  std::array<bool, kEffectCount> on{};
  std::array<std::string, kEffectCount> reason;
  bool enabled(Effect e) const { return on[size_t(e)]; }
};

// The largest bounce budget a render may ask for (groove:maxDepth).
constexpr int kMaxBounceDepth = 64;
// The most directions groove:glossyDirections may ask for (contract.py's
// MAX_GLOSSY_DIRECTIONS).
constexpr int kMaxGlossyDirections = 256;

// How the footprint is weighed on the cross-section plane (4.2).
enum class FootprintFilter { LargestAxis, Parallelogram };

// How a section-5 footprint is measured (5.5-5.6): by polygon areas (the
// default, exact for the box filter) or along its two axes, combined by
// Jones-Perry weighting (the paper's faster alternative).
enum class Section5Footprint { Polygon, Segments };

struct GrooveSettings {
  std::array<bool, kEffectCount> allowed;  // user switches (render settings / --effects)
  FootprintFilter filter = FootprintFilter::Parallelogram;
  double oversamplingTolerance = 0.25;
  int maxOversampling = 4;
  // Section 6: the largest number of specular bounces along a chain (a
  // chain that needs more ends black), and each core material's optics
  // (filled by the renderer from the scene's materials).
  int maxDepth = 8;
  std::vector<FacetOptics> optics;
  // 6.3: directions sampled from a glossy lobe (FacetOptics::glossy) at a
  // chain's first bounce; one at every later bounce. 0: off.
  int glossyDirections = 0;
  // A uniform array's copies in a footprint integrated once per period
  // (periodic_run.h); off: copy by copy, the exact reference it is tested
  // against.
  bool periodicRuns = true;
  Section5Footprint section5Footprint = Section5Footprint::Polygon;
  GrooveSettings() { allowed.fill(true); }
  const FacetOptics* opticsOf(int32_t material) const {
    return material >= 0 && size_t(material) < optics.size() ? &optics[size_t(material)] : nullptr;
  }
};

// Work counters, summed over the render (per tile, then merged).
struct GrooveCounters {
  uint64_t footprints = 0;            // hits on grooved surfaces
  uint64_t footprintsWithGrooves = 0; // the enlarged box found a groove
  uint64_t grooves = 0;               // grooves found, summed
  uint64_t facets = 0;                // unified cross-section facets, summed
  uint64_t intersectionOrEnd = 0;     // footprints with non-parallel grooves or an end
  uint64_t maskingSweeps = 0;         // equation (4) sweeps for the view
  uint64_t shadowSweeps = 0;          // equation (4) sweeps for lights
  uint64_t lightsBelow = 0;           // light samples skipped: below the surface
  uint64_t peakEnlargements = 0;      // boxes enlarged by h tan(theta)
  uint64_t oversampledFootprints = 0; // footprints split into k x k
  uint64_t subFootprints = 0;         // sub-footprints evaluated
  // Section 5 (intersections and ends), per footprint that takes that path.
  uint64_t section5Footprints = 0;    // evaluated with polygons
  uint64_t section5Fallbacks = 0;     // too many strips or grazing: evaluated as in section 4
  uint64_t section5SegmentFootprints = 0;  // of section5Footprints, measured by segments (5.6)
  uint64_t borderFootprints = 0;      // of section5Footprints, reaching the UV border (clipped to it)
  uint64_t borderFallbacks = 0;       // reaching it but evaluated as in section 4 (unclipped)
  uint64_t offSurfaceRays = 0;        // rays on past the surface for the part seeing no facet
  uint64_t crossings = 0;             // pairs of non-parallel strips, summed
  uint64_t intersectedEnds = 0;       // ends inside another groove (5.1 distance test)
  uint64_t isolatedEnds = 0;
  uint64_t corners = 0;               // ends meeting ends
  uint64_t sectionsSubtracted = 0;    // 5.3: other grooves' sections cut from a facet
  uint64_t polygonClips = 0;          // convex clips and splits
  uint64_t lineSections = 0;          // heightfield sections along wall lines
  uint64_t wallFaces = 0;             // vertical faces built
  uint64_t polygonMaskings = 0;       // 5.4: faces subtracted for the view
  uint64_t polygonShadowings = 0;     // 5.4: shadows subtracted for a light
  uint64_t faceCacheHits = 0;         // 5.6: footprints whose faces were reused
  uint64_t faceCacheMisses = 0;       // 5.6: faces built for the cache
  // Section 6 (indirect), per footprint with specular facets.
  uint64_t beams = 0;                 // 6.1: beams followed on a cross-section
  uint64_t beamEscapes = 0;           // 6.2: parts leaving the surface (scene rays)
  uint64_t beamsBeyondSection = 0;    // parts meeting the ground past the section's grooves
  uint64_t beamsNegligible = 0;       // parts below 1e-9 of the footprint, dropped
  uint64_t beamsTruncated = 0;        // beyond 16384 beams in one footprint, dropped
  uint64_t beamsApproximated = 0;     // polygon-path facets reflected without inter-reflection
  uint64_t insideViews = 0;           // footprints seen from within the solid (through glass)
  uint64_t facetShadowRays = 0;       // cast-shadow rays traced from facets below the surface
  uint64_t periodicRuns = 0;          // runs of identical copies integrated once per period
  uint64_t periodicCopies = 0;        // their interior copies, weighed in closed form
  uint64_t sectionsWidened = 0;       // sections re-placed wider for beams leaving them below a peak
  uint64_t glossyDirections = 0;      // 6.3: directions sampled from glossy lobes (grooves and plain)
  uint64_t depthExhausted = 0;        // chains cut by the bounce budget (they end black)
  uint64_t depthReached = 0;          // the deepest bounce (a maximum, not a sum)
  void add(const GrooveCounters& o);
};

}  // namespace furrow
