// Section 3 precomputation: from the flat arrays of the Python groove
// adapter to a GrooveSurface (pieces, profile bounds, common w/h/d, grid).
#pragma once
#include <string>
#include <vector>

#include "grooves/groove_data.h"

namespace furrow {

struct GrooveSurfaceInput {
  std::vector<Vec2d> profilePoints;       // all profiles' (b, w), concatenated
  std::vector<int32_t> profileCounts;     // points per profile
  std::vector<int32_t> facetMaterials;    // one per facet, core material ids
  std::vector<Vec2d> pathPoints;          // all paths' vertices, concatenated
  std::vector<int32_t> pathCounts;        // vertices per path
  std::vector<int32_t> pathProfiles;      // profile per path
  std::vector<double> pathScales;         // one per path vertex
  std::vector<uint8_t> pathCubic;         // per path: cubic Bezier (else polyline)
  std::vector<uint8_t> pathPeriodic;      // per path: closed loop
  // Per path (or empty: none): bit 0 its start, bit 1 its end lies on the
  // base mesh's UV border (kPathOpenStart / kPathOpenEnd).
  std::vector<uint8_t> pathOpenEnds;
  // Procedural arrays (GrooveArray): the path index of each template (a
  // path of the arrays above, drawn only as its copies), the copies'
  // count, unit-less direction (normalised here), pitch and phase (UV), and
  // per copy (sum of counts) the scale factor and the profile.
  std::vector<int32_t> arrayTemplates, arrayCounts;
  std::vector<Vec2d> arrayDirections;
  std::vector<double> arrayPitches, arrayPhases;
  std::vector<double> copyScales;
  std::vector<int32_t> copyProfiles;
  // The base mesh's UV border edges (a, b), the surface on their left
  // (uv_domain.h; empty: unbounded), and the UV distance below which two
  // lines are one.
  std::vector<Vec2d> borderA, borderB;
  double borderTolerance = 0;
  int gridU = 0, gridV = 0;
  bool repeat = false;
  int surfaceMaterial = -1;
};

// Throws std::invalid_argument naming the offending array on bad input.
GrooveSurface buildGrooveSurface(const GrooveSurfaceInput& in);

}  // namespace furrow
