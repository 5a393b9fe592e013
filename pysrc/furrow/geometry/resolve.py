"""Phase 2: the heightfield rule on every cell.

Over a cell each covering groove is one plane h_i (phase 1). The surface is

    H = min { h_i : h_i < 0 }   where some groove penetrates,
      = max { h_i }             elsewhere (protrusions; all h_i >= 0),
      = 0                       outside every groove (the ground).

A cell with fewer than two planes needs nothing. Otherwise it is split
until one plane realises H on the whole cell: first along the zero line of
a plane that changes sign inside the cell, then (signs now constant) along
the equality line of two competing planes that cross inside it (the
penetrating planes when some plane is negative, else all). An affine
function keeps its sign on a convex cell when it does at the vertices, so
the tests on the vertices are exact; the winner is read at the centroid.
Signs are decided on signed distances (value / |gradient|) with the
complex's eps, like every split.
"""
import math

from .cell_complex import CellComplex


def _line_of(plane):
    """Zero set of an affine height as a unit-normal line, or None when the
    height is constant."""
    gu, gv, c = plane
    n = math.hypot(gu, gv)
    if n <= 1e-300:
        return None
    return (gu / n, gv / n, c / n)


def _sign(cx, c, plane):
    """-1, 0 or +1: the plane's sign on the cell, or 2 if it changes sign."""
    line = _line_of(plane)
    eps = cx.eps
    if line is None:
        return 0 if abs(plane[2]) <= eps else (1 if plane[2] > 0 else -1)
    vals = cx.values(c, line)
    lo, hi = min(vals), max(vals)
    if lo < -eps and hi > eps:
        return 2
    if lo < -eps:
        return -1
    if hi > eps:
        return 1
    return 0


def _difference(p, q):
    return (p[0] - q[0], p[1] - q[1], p[2] - q[2])


def _crossing(cx, c, planes):
    """A line along which two of `planes` swap order inside cell c, or None."""
    eps = cx.eps
    for i in range(len(planes)):
        for j in range(i + 1, len(planes)):
            line = _line_of(_difference(planes[i], planes[j]))
            if line is None:
                continue
            vals = cx.values(c, line)
            if min(vals) < -eps and max(vals) > eps:
                return line
    return None


def height_rule(values):
    """Index of the value realising the rule among `values` (list, nonempty)."""
    neg = [i for i, h in enumerate(values) if h < 0]
    if neg:
        return min(neg, key=lambda i: values[i])
    return max(range(len(values)), key=lambda i: values[i])


def resolve(cx: CellComplex, plane_of):
    """Winner of every live cell: a member (piece, facet) or None (ground).

    plane_of(member) -> (gu, gv, c). Returns {cell: member or None}."""
    winner = {}
    stack = cx.live_cells()
    while stack:
        c = stack.pop()
        members = cx.members[c]
        if len(members) <= 1:
            winner[c] = members[0] if members else None
            continue
        planes = [plane_of(m) for m in members]
        split_line = None
        signs = []
        for p in planes:
            s = _sign(cx, c, p)
            if s == 2:
                split_line = _line_of(p)
                break
            signs.append(s)
        if split_line is None:
            competing = [p for p, s in zip(planes, signs) if s < 0] or planes
            split_line = _crossing(cx, c, competing)
        if split_line is not None:
            a, b = cx.split(c, split_line)
            if a is not None and b is not None:
                stack.extend((a, b))
                continue
        u, v = cx.centroid(c)
        winner[c] = members[height_rule([p[0] * u + p[1] * v + p[2] for p in planes])]
    return winner
