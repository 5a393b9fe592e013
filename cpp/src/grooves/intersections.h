// Paper section 5: footprints that hold non-parallel grooves (intersections,
// T-junctions, corners) or path ends. The surface there is the heightfield
// of docs/grooves.md over the straight strips that reach the footprint; it
// is built as exact convex faces (top facets clipped by the heightfield
// rule, vertical walls where it jumps) and the footprint polygon is clipped,
// masked and shadowed against them by polygon operations. One step per file:
//   find_strips.cpp          5.1 detection and the strips in the enlarged box
//   line_section.cpp         the heightfield along a line (for walls)
//   intersecting_facets.cpp  5.2-5.3 faces of the surface: facets clipped by
//                            the other grooves' sections, walls, ends
//   face_cache.cpp           5.6 faces reused by the footprints that share strips
//   domain_clipping.cpp      faces clipped to the surface's UV domain (its border)
//   polygon_occlusion.cpp    5.4-5.5 masking, shadowing, ratio by area
//   segment_occlusion.cpp    5.6 the same on the footprint's two axes, combined
//                            by Jones-Perry weighting (segment_spans.cpp: spans)
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "grooves/array_copies.h"
#include "grooves/convex_polygon.h"
#include "grooves/cross_section.h"
#include "grooves/effects.h"
#include "grooves/groove_data.h"
#include "grooves/segment_spans.h"
#include "grooves/uv_domain.h"

namespace furrow {

struct GrooveQuery;
struct GrooveScratch;

// One straight groove piece near the footprint (5.1), in coordinates
// relative to the footprint centre: the profile is placed at b = B.(X - O),
// l = T.(X - O) runs along the piece over [l0, l1]; an end with a wall at
// l0 / l1 when end0 / end1 (straight ends, perpendicular to the piece,
// docs/grooves.md), else the strip runs on beyond the region of interest.
struct Strip {
  Vec2d O, T, B;
  double l0 = 0, l1 = 0;
  bool end0 = false, end1 = false;  // a path end (not a joint) at l0 / l1
  double scale = 1;
  int32_t profile = -1;
  int32_t path = -1;
  // A polyline segment's (piece, UV tile), and whether its strip is the
  // same for every footprint (a constant scale): the face cache's key.
  uint32_t piece = 0;
  Vec2d shift{0, 0};
  bool reusable = false;
};

// A planar convex face of the surface in 3-D texture space relative to the
// footprint centre: n . X = c, outward normal n.
struct Face {
  union {  // v[0, n) only, as ConvexPolygon's storage
    Vec3d v[ConvexPolygon::kMaxVertices];
  };
  int n = 0;
  Vec3d normal;
  double c = 0;
  int32_t material = -1;
  int64_t key = -1;  // merge key as FacetContribution::key (-1 ground)
  bool ground = false;

  Face() {}
  Face(const Face& o)
      : n(o.n), normal(o.normal), c(o.c), material(o.material), key(o.key), ground(o.ground) {
    std::copy(o.v, o.v + o.n, v);
  }
  Face& operator=(const Face& o) {
    n = o.n;
    normal = o.normal;
    c = o.c;
    material = o.material;
    key = o.key;
    ground = o.ground;
    std::copy(o.v, o.v + o.n, v);
    return *this;
  }
};

// Section-5 classification of one footprint (counted in --stats).
struct Section5Kinds {
  int crossings = 0;        // pairs of non-parallel strips
  int intersectedEnds = 0;  // an end within the other groove (distance test)
  int isolatedEnds = 0;
  int corners = 0;          // two ends meeting
  int bends = 0;            // polyline joints turning by less than a crossing's angle
};

struct IntersectionScratch {
  std::vector<Strip> strips;
  std::vector<PieceCandidate> pieceKeys;  // (path, piece, shift) found, deduplicated
  // Candidate top facets (5.3): a strip facet or the ground over its region.
  struct Candidate {
    ConvexPolygon region;  // UV, relative to the footprint centre
    double ax = 0, ay = 0, az = 0;  // height z = ax x + ay y + az
    int cls = 0;                    // -1 penetrating, 0 zero height, +1 protruding
    int32_t strip = -1, facet = -1; // -1 strip: ground
    int32_t material = -1;
    int64_t key = -1;
    double b0 = 0, b1 = 0, slope = 0;  // the strip's b-range and dz/db
  };
  std::vector<Candidate> candidates;
  // Runs of one strip's candidates that together are one convex cut (or
  // one concave relief): where such a run wins over a facet it wins on one
  // convex region, subtracted once (5.3).
  struct Chain {
    int32_t first = 0, end = 0;  // candidates [first, end)
    ConvexPolygon region;        // the run's band in the footprint's region
    Vec2d lo, hi;                // its bounds
  };
  std::vector<Chain> chains;
  FragmentSet fragments;
  std::vector<Face> faces;
  // The faces were clipped to the surface's UV border (clipFacesToDomain):
  // they no longer close the solid, so a ray towards a light may leave it
  // through the cut instead of a face turned to the light, and faces turned
  // away from a light shadow too (as a triangle blocks a shadow ray from
  // either side).
  bool open = false;
  // Walls: lines already processed (to build each wall once).
  struct WallLine {
    Vec2d a, m;
    double s0, s1;
  };
  std::vector<WallLine> wallLines;
  std::vector<Vec2d> placedPoints;
  std::vector<int32_t> placedFacet;  // original facet per placed facet, -1 artificial
  std::vector<PlacedProfile> placed;
  std::vector<int32_t> placedStrip;
  struct Span {
    size_t first, n;
  };
  std::vector<Span> placedSpans;  // points of each placed profile
  UnifiedSection sectionA, sectionB;  // the two sides of a wall line
  std::vector<double> breaks;
  // Occlusion (5.4): per face its view projection and its bounds, and the
  // same towards each light.
  struct Box {
    Vec2d lo, hi;
  };
  std::vector<ConvexPolygon> viewProj, lightProj;
  std::vector<Box> viewBox, lightBox;
  std::vector<int32_t> targets, shadowers;
  FragmentSet lit;
  SegmentScratch segments;  // 5.6's two-segment alternative (segment_occlusion.cpp)
  // 5.6: the faces of recently met sets of strips (face_cache.cpp), per
  // thread; what an entry holds depends on its key alone.
  struct CachedFaces {
    const GrooveSurface* surface = nullptr;
    std::vector<Strip> strips;  // the key (piece, tile), relative to origin
    Vec2d origin{0, 0};         // UV of the first strip's first vertex, in its tile
    Vec2d lo{0, 0}, hi{0, 0};   // the strips' extent (relative to origin)
    std::vector<Face> faces;
    std::vector<Box> boxes;     // each face's UV bounds
    uint64_t used = 0;          // last use, for replacement
  };
  static constexpr int kCachedSets = 8;
  CachedFaces cache[kCachedSets];
  uint64_t cacheClock = 0;
};

// The polygon path's limits: within ~0.06 degrees of grazing (tan > 1e3)
// for the view or a light, or with more strips than this in the region, a
// footprint is evaluated by groups as in section 4 (docs/numerics.md).
constexpr double kMaxSection5Slope = 1e3;
constexpr int kMaxSection5Strips = 48;

// 5.1: the region of the footprint polygon `foot` (UV, relative to the
// footprint centre) whose faces can be seen through it or shadow what is
// seen: [seenLo, seenHi] its box swept by the view over heights [-d, h],
// [lo, hi] that swept on towards each light over (h + d), both bounded by
// the grid's extent.
struct Section5Region {
  Vec2d lo, hi, seenLo, seenHi;
  // The faces will be clipped to the UV border (IntersectionScratch::open):
  // faces turned away from a light can shadow too.
  bool open = false;
  // Can a face with (outward) normal n over the bounds [flo, fhi] matter:
  // turned towards the viewer within what can be seen, or towards a light
  // above the surface (a shadower)?
  bool needs(const GrooveQuery& q, const Vec3d& n, const Vec2d& flo, const Vec2d& fhi) const;
};
// False within ~0.06 degrees of grazing, with [lo, hi] the footprint's own
// box (where the detection looks).
bool section5Region(const GrooveSurface& surf, const GrooveQuery& q, const ConvexPolygon& foot,
                    Section5Region& r);

// The strip of polyline segment `piece` in UV tile `shift`, relative to
// `origin` (both in UV): false for a segment of zero length. Its scale is
// the segment's first vertex's (findStrips sets it where it varies).
bool segmentStrip(const GrooveSurface& surf, uint32_t piece, const Vec2d& shift,
                  const Vec2d& origin, Strip& st);

// 5.1: strips of every piece reaching the box [lo, hi] (relative to the
// footprint centre; all pieces, also joints of polylines and several
// passes of one path); returns the footprint's classification.
Section5Kinds findStrips(const GrooveSurface& surf, const GrooveQuery& q, const Vec2d& lo,
                         const Vec2d& hi, IntersectionScratch& s);

// The heightfield along the line a + s m, s in [s0, s1] (m unit), evaluated
// on the side `side` (+1 left of m, -1 right) where the line runs on a jump:
// the unified section of every strip's restriction to the line. out.sources
// name (strip, original facet) or (-1, -1) for ground / strip ends.
void lineSection(const GrooveSurface& surf, const Strip* strips, int count, const Vec2d& a,
                 const Vec2d& m, int side, double s0, double s1, IntersectionScratch& s,
                 UnifiedSection& out);

// 5.2-5.3: the faces of the surface of s.strips over the region [r.lo,
// r.hi] (UV, relative to the strips' origin) that can matter to the view
// and lights of `cull` (r.needs; every face when null): top facets as the
// heightfield rule leaves them (each facet minus the parts other grooves cut
// away or cover), the ground, and the vertical walls (profile walls,
// straight ends, cuts of protrusions). minArea: the scale below which
// slivers are dropped (1e-12 of it).
void buildFaces(const GrooveSurface& surf, const GrooveQuery* cull, const Section5Region& r,
                double minArea, IntersectionScratch& s, GrooveCounters& counters);

// 5.2-5.3 with 5.6: s.faces for the footprint of q with region r and strips
// s.strips (relative to its centre). Straight strips of constant scale are
// the same surface for every footprint that meets the same set of them, so
// their faces are built once over the strips' whole extent, cached, and
// moved and cut to each footprint's region (with plain ground where the
// region reaches beyond that extent); other strips are built over the
// region.
void footprintFaces(const GrooveSurface& surf, const GrooveQuery& q, const Section5Region& r,
                    double minArea, IntersectionScratch& s, GrooveCounters& counters);

// The faces (relative to the footprint centre) clipped to the surface's UV
// domain, its half-planes `planes` relative to the same centre
// (UvDomain::relativeTo): a face wholly beyond the border is dropped, one
// across it cut there (walls included), so that nothing beyond D is seen,
// masks or shadows. The plane of a face is unchanged (Face::c stays).
void clipFacesToDomain(const std::vector<HalfPlane>& planes, std::vector<Face>& faces);

// Does some strip's band (its profile's b-range, scaled, over [l0, l1])
// within the region r reach past the UV border (`planes` as above)? Only
// then is the surface there other than inside D: grooves that stay inside
// (parallel to the border, or ending before it) leave the footprint on its
// path, and plain ground over the border is the base mesh's outline, which
// the coverage edges antialias (docs/conventions.md).
bool stripsCrossBorder(const GrooveSurface& surf, const std::vector<HalfPlane>& planes,
                       const Section5Region& r, const std::vector<Strip>& strips);

// 5.4-5.5: each face's share of the footprint polygon `foot` (UV, relative
// to the centre), visible from E (masking) and lit by each light
// (shadowing), appended to scratch.facets / rLit with `weight`.
void polygonRatios(const GrooveSurface& surf, const EffectPlan& plan, const GrooveQuery& q,
                   const ConvexPolygon& foot, double weight, IntersectionScratch& s,
                   GrooveScratch& out, GrooveCounters& counters);

// 5.6's alternative to polygonRatios: the same faces, occluders and
// outputs, measured along the footprint's two axes (q.A1, q.A2 through its
// centre) by length and combined by Jones-Perry weighting.
void segmentRatios(const GrooveSurface& surf, const EffectPlan& plan, const GrooveQuery& q,
                   double weight, IntersectionScratch& s, GrooveScratch& out);

}  // namespace furrow
