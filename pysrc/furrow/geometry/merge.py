"""Phase 2b: merge neighbouring cells that the carving cut needlessly.

Lines of one piece cross the cells of its neighbours (a split line crosses
its whole cell), so after the rule is resolved many adjacent cells of the
same base triangle carry the same plane. Two such cells sharing exactly one
edge are merged when their union is convex, and a vertex left straight
(180 degrees) with only two edges is removed from every cell around it.
The surface is unchanged; the complex stays conforming. Cells of different
base triangles merge when the triangles share one affine UV -> world map.
"""
from .cell_complex import CellComplex, _key

STRAIGHT_SIN = 1e-9


def _turn(cx, a, b, c):
    """Cross product of (b - a) and (c - b), and the edge lengths' product."""
    us, vs = cx.us, cx.vs
    e1u, e1v = us[b] - us[a], vs[b] - vs[a]
    e2u, e2v = us[c] - us[b], vs[c] - vs[b]
    return e1u * e2v - e1v * e2u, ((e1u * e1u + e1v * e1v) * (e2u * e2u + e2v * e2v)) ** 0.5


def _union(cx, C, D, a, b):
    """Vertex list of C u D across their edge a-b, or None if not convex."""
    pc, pd = cx.cells[C], cx.cells[D]
    i, j = pc.index(a), pd.index(b)
    nc, nd = len(pc), len(pd)
    if pc[(i + 1) % nc] != b:               # walk C so that it runs ... a, b
        pc = pc[::-1]
        i = pc.index(a)
    if pd[(j + 1) % nd] != a:               # and D so that it runs ... b, a
        pd = pd[::-1]
        j = pd.index(b)
    # C from b round to a, then D from a (exclusive) round to b (exclusive).
    ring = [pc[(i + 1 + k) % nc] for k in range(nc)]            # b ... a
    ring += [pd[(j + 2 + k) % nd] for k in range(nd - 2)]        # after a ... before b
    if len(set(ring)) != len(ring):
        return None
    n = len(ring)
    sign = 0.0
    for k in range(n):
        cr, ln = _turn(cx, ring[k - 1], ring[k], ring[(k + 1) % n])
        if abs(cr) <= STRAIGHT_SIN * ln:
            continue
        if sign == 0.0:
            sign = cr
        elif (cr > 0) != (sign > 0):
            return None
    return ring


def _drop_straight(cx: CellComplex, v, cell):
    """Remove vertex v from every cell if it has two collinear edges only."""
    verts = cx.cells[cell]
    n = len(verts)
    i = verts.index(v)
    x, y = verts[i - 1], verts[(i + 1) % n]
    k1, k2 = _key(x, v), _key(v, y)
    around1, around2 = cx.edges.get(k1, []), cx.edges.get(k2, [])
    if set(around1) != set(around2):
        return
    cr, ln = _turn(cx, x, v, y)
    if abs(cr) > STRAIGHT_SIN * ln:
        return
    for d in list(around1):
        if len(cx.cells[d]) <= 3:
            return
    k = _key(x, y)
    if k in cx.edges:  # x-y is already an edge: removing v would fold cells
        return
    for d in list(around1):
        cx.cells[d].remove(v)
    cx.edges.pop(k1)
    cx.edges.pop(k2)
    cx.edges.setdefault(k, []).extend(around1)


def merge_cells(cx: CellComplex, winner, group):
    """Merge cells in place; updates `winner`. group[tri]: cells of base
    triangles of one group (one affine map) may merge. Returns the number
    of merges."""
    merges = 0
    work = list(cx.edges)
    while work:
        key = work.pop()
        cells = cx.edges.get(key)
        if cells is None or len(cells) != 2:
            continue
        C, D = cells
        if (winner.get(C, 0) != winner.get(D, 1)
                or group[cx.tri[C]] != group[cx.tri[D]]):
            continue
        a, b = key
        if len(set(cx.cells[C]) & set(cx.cells[D])) != 2:
            continue
        ring = _union(cx, C, D, a, b)
        if ring is None:
            continue
        members = tuple(dict.fromkeys(cx.members[C] + cx.members[D]))
        w, tri = winner.pop(C), cx.tri[C]
        winner.pop(D)
        cx._kill(C)
        cx._kill(D)
        U = cx.add_cell(ring, tri, members)
        winner[U] = w
        for v in (a, b):
            if v in cx.cells[U]:
                _drop_straight(cx, v, U)
        verts = cx.cells[U]
        work.extend(_key(verts[i], verts[(i + 1) % len(verts)]) for i in range(len(verts)))
        merges += 1
    return merges
