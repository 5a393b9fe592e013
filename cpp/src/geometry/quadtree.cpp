// Phase 0: keep the carving local with a UV quadtree (docs/geometry.md).
//
// A split line crosses its whole cell, so on a large cell the end lines and
// breaklines of many short, differently oriented pieces (circles, scratches,
// polyline joints) would cut each other everywhere: a quadratic arrangement.
// Before carving, the cells are therefore cut along quadtree lines wherever
// that could happen: a node is split in four while more than kMaxPieces
// strips meet it, their lines in that node have more than one direction
// (breaklines run along T; an end line, along B, counts only when the
// strip's end is in the node) and the node is larger than half the
// narrowest of those strips (below that, halving no longer separates them).
// Parallel grooves without ends in a node (the figure-14 case) never split
// it. The extra lines only add cells; the surface is unchanged. A child
// node tests only the strips that met its parent (the only ones that can
// meet it).
#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/phases.h"

namespace furrow::geometry {
namespace {

constexpr size_t kMaxPieces = 16;
constexpr int kMaxDepth = 14;
constexpr double kAngleTol = 1e-6;

// x mod pi in [0, pi), as Python's % (directions are angles mod pi).
double modPi(double x) {
  const double r = std::fmod(x, M_PI);
  return r < 0 ? r + M_PI : r;
}

struct StripBoxes {
  std::vector<Vec2d> lo, hi;
  std::vector<std::array<Vec2d, 4>> endLo, endHi;  // up to 4 end edges per strip
  std::vector<double> tAngle, bAngle, width;

  explicit StripBoxes(const std::vector<Strip>& strips) {
    const size_t n = strips.size();
    lo.resize(n);
    hi.resize(n);
    endLo.resize(n);
    endHi.resize(n);
    tAngle.resize(n);
    bAngle.resize(n);
    width.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const Strip& s = strips[i];
      lo[i] = hi[i] = s.polygon[0];
      for (const Vec2d& p : s.polygon) {
        lo[i] = {std::min(lo[i].x, p.x), std::min(lo[i].y, p.y)};
        hi[i] = {std::max(hi[i].x, p.x), std::max(hi[i].y, p.y)};
      }
      endLo[i].fill({INFINITY, INFINITY});
      endHi[i].fill({-INFINITY, -INFINITY});
      for (size_t k = 0; k < std::min<size_t>(4, s.endSegments.size()); ++k) {
        const auto& [p, q] = s.endSegments[k];
        endLo[i][k] = {std::min(p.x, q.x), std::min(p.y, q.y)};
        endHi[i][k] = {std::max(p.x, q.x), std::max(p.y, q.y)};
      }
      tAngle[i] = modPi(std::atan2(s.T.y, s.T.x));
      bAngle[i] = modPi(tAngle[i] + 0.5 * M_PI);
      width[i] = std::max(s.bHi - s.bLo, 1e-300);
    }
  }
};

int directions(std::vector<double>& a) {
  if (a.size() <= 1) return int(a.size());
  std::sort(a.begin(), a.end());
  int count = 1;
  for (size_t i = 1; i < a.size(); ++i) count += a[i] - a[i - 1] > kAngleTol;
  if (a.back() - a.front() > M_PI - kAngleTol && count > 1) --count;  // 0 and pi: one direction
  return count;
}

bool overlaps(Vec2d lo, Vec2d hi, Vec2d inLo, Vec2d inHi) {
  return lo.x < inHi.x && lo.y < inHi.y && hi.x > inLo.x && hi.y > inLo.y;
}

// Does the node need splitting? meet: the candidates that meet it.
bool needsSplit(const StripBoxes& boxes, const std::vector<int32_t>& candidates, Vec2d lo,
                Vec2d hi, double size, double tol, std::vector<int32_t>& meet,
                std::vector<double>& angles) {
  const Vec2d inLo{lo.x + tol, lo.y + tol}, inHi{hi.x - tol, hi.y - tol};  // touching is not meeting
  meet.clear();
  for (int32_t i : candidates)
    if (overlaps(boxes.lo[size_t(i)], boxes.hi[size_t(i)], inLo, inHi)) meet.push_back(i);
  if (meet.size() <= kMaxPieces) return false;
  double narrowest = INFINITY;
  for (int32_t i : meet) narrowest = std::min(narrowest, boxes.width[size_t(i)]);
  if (size < 0.5 * narrowest) return false;
  angles.clear();
  for (int32_t i : meet) angles.push_back(boxes.tAngle[size_t(i)]);
  for (int32_t i : meet)
    for (int k = 0; k < 4; ++k)
      if (overlaps(boxes.endLo[size_t(i)][size_t(k)], boxes.endHi[size_t(i)][size_t(k)], inLo, inHi)) {
        angles.push_back(boxes.bAngle[size_t(i)]);
        break;
      }
  return directions(angles) > 1;
}

struct Node {
  Vec2d lo, hi;
  std::vector<int32_t> cells, strips;
  int depth;
};

}  // namespace

int subdivide(CellComplex& cx, const std::vector<Strip>& strips) {
  if (strips.empty()) return 0;
  const StripBoxes boxes(strips);
  Node root;
  root.depth = 0;
  Vec2d lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  for (int32_t c = 0; c < int32_t(cx.cellCount()); ++c) {
    if (!cx.alive(c)) continue;
    root.cells.push_back(c);
    for (int i = 0; i < cx.size(c); ++i) {
      const Vec2d p = cx.vertex(cx.verts(c)[i]);
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  }
  if (root.cells.empty()) return 0;
  const double size = std::max(hi.x - lo.x, hi.y - lo.y);
  root.lo = lo;
  root.hi = {lo.x + size, lo.y + size};  // a square root node
  for (int32_t i = 0; i < int32_t(strips.size()); ++i) root.strips.push_back(i);
  std::vector<Node> stack;
  stack.push_back(std::move(root));
  std::vector<double> angles;
  int splits = 0;
  while (!stack.empty()) {
    Node node = std::move(stack.back());
    stack.pop_back();
    const double nsize = node.hi.x - node.lo.x;
    std::vector<int32_t> meet;
    if (node.depth >= kMaxDepth ||
        !needsSplit(boxes, node.strips, node.lo, node.hi, nsize, cx.eps, meet, angles))
      continue;
    ++splits;
    const Vec2d mid = (node.lo + node.hi) * 0.5;
    std::array<std::vector<int32_t>, 4> quads;  // (left / right) + 2 (below / above)
    for (int32_t c : node.cells) {
      if (!cx.alive(c)) continue;
      const auto [left, right] = cx.split(c, {1.0, 0.0, -mid.x});
      for (const auto& [side, part] : {std::pair{0, left}, {1, right}}) {
        if (part < 0) continue;
        const auto [below, above] = cx.split(part, {0.0, 1.0, -mid.y});
        if (below >= 0) quads[size_t(side)].push_back(below);
        if (above >= 0) quads[size_t(side) + 2].push_back(above);
      }
    }
    for (int q = 0; q < 4; ++q) {
      Node child;
      child.lo = {q % 2 == 0 ? node.lo.x : mid.x, q < 2 ? node.lo.y : mid.y};
      child.hi = {child.lo.x + 0.5 * nsize, child.lo.y + 0.5 * nsize};
      child.cells = std::move(quads[size_t(q)]);
      child.strips = meet;
      child.depth = node.depth + 1;
      stack.push_back(std::move(child));
    }
  }
  return splits;
}

}  // namespace furrow::geometry
