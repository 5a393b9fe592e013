#include "grooves/effects.h"

namespace furrow {

namespace {
const char* const kNames[kEffectCount] = {"masking", "shadowing",  "peaks",    "intersections",
                                          "ends",    "oversampling", "indirect", "transmission",
                                          "glossy_indirect"};
}

const char* effectName(Effect e) { return kNames[int(e)]; }

bool effectFromName(const std::string& name, Effect& out) {
  for (int i = 0; i < kEffectCount; ++i)
    if (name == kNames[i]) {
      out = Effect(i);
      return true;
    }
  return false;
}

void GrooveCounters::add(const GrooveCounters& o) {
  footprints += o.footprints;
  footprintsWithGrooves += o.footprintsWithGrooves;
  grooves += o.grooves;
  facets += o.facets;
  intersectionOrEnd += o.intersectionOrEnd;
  maskingSweeps += o.maskingSweeps;
  shadowSweeps += o.shadowSweeps;
  lightsBelow += o.lightsBelow;
  peakEnlargements += o.peakEnlargements;
  oversampledFootprints += o.oversampledFootprints;
  subFootprints += o.subFootprints;
  section5Footprints += o.section5Footprints;
  section5Fallbacks += o.section5Fallbacks;
  borderFootprints += o.borderFootprints;
  borderFallbacks += o.borderFallbacks;
  offSurfaceRays += o.offSurfaceRays;
  section5SegmentFootprints += o.section5SegmentFootprints;
  crossings += o.crossings;
  intersectedEnds += o.intersectedEnds;
  isolatedEnds += o.isolatedEnds;
  corners += o.corners;
  sectionsSubtracted += o.sectionsSubtracted;
  polygonClips += o.polygonClips;
  lineSections += o.lineSections;
  wallFaces += o.wallFaces;
  polygonMaskings += o.polygonMaskings;
  polygonShadowings += o.polygonShadowings;
  faceCacheHits += o.faceCacheHits;
  faceCacheMisses += o.faceCacheMisses;
  beams += o.beams;
  beamEscapes += o.beamEscapes;
  beamsBeyondSection += o.beamsBeyondSection;
  beamsNegligible += o.beamsNegligible;
  beamsTruncated += o.beamsTruncated;
  beamsApproximated += o.beamsApproximated;
  insideViews += o.insideViews;
  facetShadowRays += o.facetShadowRays;
  periodicRuns += o.periodicRuns;
  periodicCopies += o.periodicCopies;
  sectionsWidened += o.sectionsWidened;
  glossyDirections += o.glossyDirections;
  depthExhausted += o.depthExhausted;
  depthReached = depthReached > o.depthReached ? depthReached : o.depthReached;
}

}  // namespace furrow
