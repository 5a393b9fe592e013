// Paper 4.1 and 5.1 for both forms of a groove set: the path pieces a box
// meets, from the grid (authored paths) and, analytically, from the
// procedural arrays (no grid): a copy k meets the box when its offset
// u = phase + k pitch along the array direction lies in the interval that
// the box, projected onto the direction (per UV axis, and across a straight
// piece), allows; dividing by the pitch gives the copies. Downstream every
// candidate is the same: a piece, its path, profile, scale and shift.
#pragma once
#include <cmath>

#include "grooves/groove_data.h"

namespace furrow {

struct PieceCandidate {
  uint32_t piece = 0;    // first vertex, in the CSR storage
  uint32_t csrPath = 0;  // the CSR path holding it (an array's template)
  int32_t path = -1;     // path id (an array copy's: pathCount() + copy index)
  int32_t profile = 0;
  double scale = 1;      // factor on the piece's own scales (a copy's)
  Vec2d shift;           // UV translation of the piece: repeat tile plus array offset
  // With runs (visitCandidates): the copies copy0 .. copy0 + copies - 1 of
  // a uniform array (GrooveArray::uniform) in one candidate, named by copy0
  // (path, shift); tile is the repeat tile.
  long copies = 1, copy0 = 0;
  int32_t array = -1;
  Vec2d tile;
};

// The copies [k0, k1] of array `a` whose piece `pb` has bounds meeting
// the box [lo, hi] and, for a straight piece, whose line crosses the box's
// extent across it; false when there is none.
bool copyRange(const GrooveSurface& surf, const GrooveArray& a, const PieceBounds& pb,
               const Vec2d& lo, const Vec2d& hi, long& k0, long& k1);

// For a surface of straight one-segment arrays only
// (GrooveSurface::straightArraysOnly): does some copy's end point lie
// within w of the box [lo, hi] (ends on the UV border are no ends:
// GrooveSurface::openStart)? Where none does, section 5's detection
// can find no end there (an end counts within its half-width <= w of the
// region), and such a surface has neither crossings nor joints.
bool arrayEndsNear(const GrooveSurface& surf, const Vec2d& lo, const Vec2d& hi);

// Copy k of array surf.arrays[ai] through its template piece `piece`, in
// repeat tile `tile`, as a candidate standing for `copies` copies from k.
inline PieceCandidate copyCandidate(const GrooveSurface& surf, size_t ai, uint32_t piece, long k,
                                    const Vec2d& tile, long copies = 1) {
  const GrooveArray& a = surf.arrays[ai];
  const uint32_t copy = a.firstCopy + uint32_t(k);
  return PieceCandidate{piece, a.templatePath, int32_t(surf.pathCount() + copy),
                        surf.copyProfile[copy], double(surf.copyScale[copy]), tile + a.offset(k),
                        copies, k, int32_t(ai), tile};
}

// Calls visit(PieceCandidate) for every piece the grid lists in the box
// (its boundary cells unless wholeBox, PathGrid::visitBoxBoundary) and every
// array copy meeting it. With repeat the copies are tried in the tiles
// next to the box, or only in tile 0 for a box wider than a tile (as the
// grid does). A candidate may be visited more than once. With runs, the
// copies of a uniform array meeting the box in one tile come as one
// candidate (PieceCandidate::copies).
template <class Visit>
void visitCandidates(const GrooveSurface& surf, const Vec2d& lo, const Vec2d& hi, bool wholeBox,
                     Visit&& visit, bool runs = false) {
  surf.grid.visitBoxBoundary(lo, hi, [&](uint32_t piece, Vec2d shift) {
    const uint32_t path = surf.pathOfPiece(piece);
    visit(PieceCandidate{piece, path, int32_t(path), surf.pathProfile[path], 1.0, shift});
  }, wholeBox);
  if (surf.arrays.empty()) return;
  auto tiles = [&](double a, double b, long& t0, long& t1) {
    t0 = t1 = 0;
    if (surf.repeat && b - a < 1) {  // clampedCell: a box far off the tile must not overflow
      t0 = clampedCell(a) - 1;
      t1 = clampedCell(b) + 1;
    }
  };
  long i0, i1, j0, j1;
  tiles(lo.x, hi.x, i0, i1);
  tiles(lo.y, hi.y, j0, j1);
  for (long j = j0; j <= j1; ++j)
    for (long i = i0; i <= i1; ++i) {
      const Vec2d tile{double(i), double(j)};
      for (size_t ai = 0; ai < surf.arrays.size(); ++ai) {
        const GrooveArray& a = surf.arrays[ai];
        for (uint32_t p = a.firstPiece; p < a.firstPiece + a.pieceCount; ++p) {
          const PieceBounds& pb = surf.arrayPieces[p];
          long k0, k1;
          if (!copyRange(surf, a, pb, lo - tile, hi - tile, k0, k1)) continue;
          const long step = runs && a.uniform ? k1 - k0 + 1 : 1;
          for (long k = k0; k <= k1; k += step) visit(copyCandidate(surf, ai, pb.id, k, tile, step));
        }
      }
    }
}

}  // namespace furrow
