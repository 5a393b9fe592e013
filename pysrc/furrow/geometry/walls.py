"""Phase 4: vertical walls where the heightfield jumps.

H is discontinuous along profile walls (equal consecutive b), at the end
lines of a nonperiodic piece, and where a penetrating groove cuts a
protrusion (the rule switches from max to min). In the complex such a line
is made of cell edges whose two cells give different heights at the edge's
ends. On each such edge a wall joins the two lifted edges: a quad, or one
triangle where the heights agree at one end. An edge whose jump changes
sign along it is first split at the crossing (into both cells), so walls
never twist.

Material (as the grooves method's unified section): the profile's vertical
facet lying on the edge that overlaps the jump the most, else the material
of the higher side (the wall is the side of the cut material).
"""
from .cell_complex import CellComplex
from .fan import fan


def _height(plane, u, v):
    return 0.0 if plane is None else plane[0] * u + plane[1] * v + plane[2]


def _pairs(cx: CellComplex, winner):
    """(a, b, C, D) for every interior edge between cells of different winners."""
    for (a, b), cells in list(cx.edges.items()):
        if len(cells) == 2:
            C, D = cells
            if winner.get(C) != winner.get(D):
                yield a, b, C, D


def split_twisting_jumps(cx: CellComplex, winner, plane_of):
    eps = cx.eps
    us, vs = cx.us, cx.vs
    pl = {c: (None if m is None else plane_of(m)) for c, m in winner.items()}
    for a, b, C, D in list(_pairs(cx, winner)):
        da = _height(pl[C], us[a], vs[a]) - _height(pl[D], us[a], vs[a])
        db = _height(pl[C], us[b], vs[b]) - _height(pl[D], us[b], vs[b])
        if (da > eps and db < -eps) or (da < -eps and db > eps):
            t = da / (da - db)
            k = cx.add_vertex(us[a] + t * (us[b] - us[a]), vs[a] + t * (vs[b] - vs[a]))
            cx.insert_on_edge(a, b, k)


def _wall_material(cx, strips, winner, material_of, a, b, C, D, hc, hd):
    us, vs = cx.us, cx.vs
    mu, mv = 0.5 * (us[a] + us[b]), 0.5 * (vs[a] + vs[b])
    lo, hi = min(hc, hd), max(hc, hd)
    best, best_overlap = None, cx.eps
    pieces = {m[0] for m in cx.members[C] + cx.members[D]}
    for p in pieces:
        s = strips[p]
        if not s.vertical:
            continue
        if not s.inside(mu, mv, cx.eps):
            continue
        _, _, sc = s.local(mu, mv)
        for k in s.vertical:
            line = s.breaklines[k]
            if (abs(line[0] * us[a] + line[1] * vs[a] + line[2]) > 10 * cx.eps
                    or abs(line[0] * us[b] + line[1] * vs[b] + line[2]) > 10 * cx.eps):
                continue
            w0, w1 = sorted((sc * s.ws[k], sc * s.ws[k + 1]))
            overlap = min(hi, w1) - max(lo, w0)
            if overlap > best_overlap:
                best, best_overlap = (p, k), overlap
    if best is not None:
        return material_of(best)
    return material_of(winner[C] if hc >= hd else winner[D])


def _side(levels, h_from, h_to, eps):
    """World ids at one wall end from height h_from to h_to, including every
    welded vertex in between (other walls end there: no T-junctions)."""
    lo, hi = min(h_from, h_to), max(h_from, h_to)
    ids = [(h, w) for h, w in levels if lo - eps <= h <= hi + eps]
    ids.sort(reverse=h_from > h_to)
    return ids


def build_walls(cx: CellComplex, winner, plane_of, material_of, strips, wid, levels, lifted):
    """Wall triangles [(w0, w1, w2)], their materials and UV edge directions."""
    eps = cx.eps
    us, vs = cx.us, cx.vs
    pl = {c: (None if m is None else plane_of(m)) for c, m in winner.items()}
    tris, mats, dirs = [], [], []
    for a, b, C, D in _pairs(cx, winner):
        aC, aD, bC, bD = wid[(C, a)], wid[(D, a)], wid[(C, b)], wid[(D, b)]
        if aC == aD and bC == bD:
            continue
        hc = _height(pl[C], 0.5 * (us[a] + us[b]), 0.5 * (vs[a] + vs[b]))
        hd = _height(pl[D], 0.5 * (us[a] + us[b]), 0.5 * (vs[a] + vs[b]))
        mat = _wall_material(cx, strips, winner, material_of, a, b, C, D, hc, hd)
        # Polygon in the wall's plane, coordinates (position along a-b, height).
        side_a = _side(levels[a], lifted.height[aC], lifted.height[aD], eps)   # C -> D
        side_b = _side(levels[b], lifted.height[bD], lifted.height[bC], eps)   # D -> C
        coords = [(0.0, h) for h, _ in side_a] + [(1.0, h) for h, _ in side_b]
        ids = [w for _, w in side_a] + [w for _, w in side_b]

        def centroid_vertex():
            hm = sum(h for _, h in coords) / len(coords)
            return lifted.add((0.5 * (us[a] + us[b]), 0.5 * (vs[a] + vs[b])), hm, cx.tri[C])

        wall = fan(coords, ids, centroid_vertex)
        tris.extend(wall)
        mats.extend([mat] * len(wall))
        dirs.extend([(us[b] - us[a], vs[b] - vs[a])] * len(wall))
    return tris, mats, dirs
