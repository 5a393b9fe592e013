// Phase 2: the heightfield rule on every cell (docs/geometry.md).
//
// Over a cell each covering groove is one plane h_i (phase 1). The surface is
//
//     H = min { h_i : h_i < 0 }   where some groove penetrates,
//       = max { h_i }             elsewhere (protrusions; all h_i >= 0),
//       = 0                       outside every groove (the ground).
//
// A cell with fewer than two planes needs nothing. Otherwise it is split
// until one plane realises H on the whole cell: first along the zero line of
// a plane that changes sign inside the cell, then (signs now constant) along
// the equality line of two competing planes (the penetrating planes when
// some plane is negative, else all) that win at different vertices and
// cross inside it. An affine function keeps its sign on a convex cell when
// it does at the vertices, so the tests on the vertices are exact: when one
// plane wins at every vertex it wins on the whole cell (its difference to
// any other plane has one sign at the vertices), so only the planes that win
// somewhere need comparing. The winner is read at the centroid.
// Signs are decided on signed distances (value / |gradient|) with the
// complex's eps, like every split.
#include <algorithm>
#include <cmath>

#include "geometry/phases.h"

namespace furrow::geometry {
namespace {

// Zero set of an affine height as a unit-normal line; false when constant.
bool lineOf(double gu, double gv, double c, Line& out) {
  const double n = std::sqrt(gu * gu + gv * gv);
  if (n <= 1e-300) return false;
  out = {gu / n, gv / n, c / n};
  return true;
}

void range(const CellComplex& cx, int32_t c, const Line& l, double& lo, double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  const int32_t* v = cx.verts(c);
  for (int i = 0, n = cx.size(c); i < n; ++i) {
    const double x = l.at(cx.us[size_t(v[i])], cx.vs[size_t(v[i])]);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
}

// -1, 0 or +1: the plane's sign on the cell, or 2 if it changes sign.
int sign(const CellComplex& cx, int32_t c, const Plane& p) {
  Line l;
  const double eps = cx.eps;
  if (!lineOf(p.gu, p.gv, p.c, l)) return std::abs(p.c) <= eps ? 0 : (p.c > 0 ? 1 : -1);
  double lo, hi;
  range(cx, c, l, lo, hi);
  if (lo < -eps && hi > eps) return 2;
  if (lo < -eps) return -1;
  if (hi > eps) return 1;
  return 0;
}

// A line along which two of the planes that win at the cell's vertices (the
// lowest when `lowest`, else the highest) swap order inside cell c.
bool crossing(const CellComplex& cx, int32_t c, const std::vector<const Plane*>& planes,
              bool lowest, std::vector<size_t>& winners, Line& out) {
  winners.clear();
  const int32_t* v = cx.verts(c);
  for (int k = 0, n = cx.size(c); k < n; ++k) {
    const double u = cx.us[size_t(v[k])], w = cx.vs[size_t(v[k])];
    size_t best = 0;
    double hb = planes[0]->at(u, w);
    for (size_t i = 1; i < planes.size(); ++i) {
      const double h = planes[i]->at(u, w);
      if (lowest ? h < hb : h > hb) {
        best = i;
        hb = h;
      }
    }
    if (std::find(winners.begin(), winners.end(), best) == winners.end()) winners.push_back(best);
  }
  for (size_t i = 0; i < winners.size(); ++i)
    for (size_t j = i + 1; j < winners.size(); ++j) {
      const Plane &p = *planes[winners[i]], &q = *planes[winners[j]];
      if (!lineOf(p.gu - q.gu, p.gv - q.gv, p.c - q.c, out)) continue;
      double lo, hi;
      range(cx, c, out, lo, hi);
      if (lo < -cx.eps && hi > cx.eps) return true;
    }
  return false;
}

}  // namespace

void resolve(CellComplex& cx, const std::vector<Strip>& strips, std::vector<Member>& winner,
             PeakMeter& meter) {
  std::vector<int32_t> stack;
  for (int32_t c = 0; c < int32_t(cx.cellCount()); ++c)
    if (cx.alive(c)) stack.push_back(c);
  std::vector<Member> members;
  std::vector<const Plane*> planes, competing;
  std::vector<int> signs;
  std::vector<size_t> winners;
  while (!stack.empty()) {
    const int32_t c = stack.back();
    stack.pop_back();
    if (winner.size() < cx.cellCount()) winner.resize(cx.cellCount() + cx.cellCount() / 2);
    cx.members(c, members);
    if (members.size() <= 1) {
      winner[size_t(c)] = members.empty() ? Member{} : members[0];
      continue;
    }
    planes.clear();
    for (const Member& m : members) planes.push_back(&planeOf(strips, m));
    Line split;
    bool found = false;
    signs.clear();
    for (const Plane* p : planes) {
      const int s = sign(cx, c, *p);
      if (s == 2) {
        found = lineOf(p->gu, p->gv, p->c, split);
        break;
      }
      signs.push_back(s);
    }
    if (!found) {
      competing.clear();
      for (size_t i = 0; i < planes.size(); ++i)
        if (signs[i] < 0) competing.push_back(planes[i]);
      found = competing.empty() ? crossing(cx, c, planes, false, winners, split)
                                : crossing(cx, c, competing, true, winners, split);
    }
    if (found) {
      const auto [a, b] = cx.split(c, split);
      if (a >= 0 && b >= 0) {
        stack.push_back(a);
        stack.push_back(b);
        continue;
      }
    }
    // The rule at the centroid: the lowest penetrating plane, else the highest.
    const Vec2d m = cx.centroid(c);
    size_t best = 0;
    bool neg = false;
    for (size_t i = 0; i < planes.size(); ++i) {
      const double h = planes[i]->at(m.x, m.y), hb = planes[best]->at(m.x, m.y);
      if (h < 0 && (!neg || h < hb)) {
        best = i;
        neg = true;
      } else if (!neg && h > hb) {
        best = i;
      }
    }
    winner[size_t(c)] = members[best];
  }
  meter.note(stack.capacity() * sizeof(int32_t));
  winner.resize(cx.cellCount());
}

}  // namespace furrow::geometry
