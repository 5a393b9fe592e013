"""Phase 3: lift the resolved cells to world triangles.

Each cell's vertices get the height of the cell's winning plane (0 on
ground); a vertex shared by cells gets one world vertex per distinct height
(heights within eps are welded), so continuous parts of the surface share
vertices and jumps leave two vertices one above the other for a wall. A
cell is a convex polygon, possibly with collinear vertices inserted by its
neighbours' splits: it is fanned from a corner whose two edges have no such
vertex, or else from its centroid, so that no triangle is degenerate and no
edge passes through another triangle's vertex (a watertight mesh).
"""
import numpy as np

from .base_mesh import BaseMesh
from .cell_complex import CellComplex
from .fan import fan

class Lifted:
    """World vertices being built: uv (k, 2), height (k,), tri (k,) lists,
    then points (k, 3) after finish()."""

    def __init__(self):
        self.uv, self.height, self.tri = [], [], []
        self.points = None

    def add(self, uv, h, tri):
        self.uv.append(uv)
        self.height.append(h)
        self.tri.append(tri)
        return len(self.height) - 1

    def finish(self, base: BaseMesh):
        uv = np.array(self.uv, dtype=np.float64).reshape(-1, 2)
        h = np.array(self.height, dtype=np.float64)
        tri = np.array(self.tri, dtype=np.int64)
        self.points = base.lift(tri, uv, h) if len(h) else np.zeros((0, 3))
        return self.points


def cell_heights(cx: CellComplex, winner, plane_of):
    """{cell: [height per vertex]} from the winning planes."""
    out = {}
    us, vs = cx.us, cx.vs
    for c, m in winner.items():
        verts = cx.cells[c]
        if m is None:
            out[c] = [0.0] * len(verts)
        else:
            gu, gv, k = plane_of(m)
            out[c] = [gu * us[v] + gv * vs[v] + k for v in verts]
    return out


def weld(cx: CellComplex, heights, lifted: Lifted, eps):
    """World vertex ids: ({(cell, vertex id): index into lifted},
    {vertex id: [(height, index)] ascending})."""
    cells = list(heights)
    vid, hh, owner = [], [], []
    for c in cells:
        vid.extend(cx.cells[c])
        hh.extend(heights[c])
        owner.extend([c] * len(heights[c]))
    vid = np.array(vid, dtype=np.int64)
    hh = np.array(hh, dtype=np.float64)
    order = np.lexsort((hh, vid))
    sv, sh = vid[order], hh[order]
    new = np.ones(len(order), bool)
    new[1:] = (sv[1:] != sv[:-1]) | (sh[1:] - sh[:-1] > eps)
    cluster = np.cumsum(new) - 1
    first = np.nonzero(new)[0]
    base_index = len(lifted.height)
    us, vs = cx.us, cx.vs
    for i in first.tolist():
        v = int(sv[i])
        lifted.add((us[v], vs[v]), float(sh[i]), cx.tri[owner[order[i]]])
    ids = np.empty(len(order), np.int64)
    ids[order] = cluster + base_index
    wid = {}
    for (c, v, w) in zip(owner, vid.tolist(), ids.tolist()):
        wid[(c, v)] = w
    levels = {}  # vertex id -> [(height, world id)] ascending
    for i in first.tolist():
        levels.setdefault(int(sv[i]), []).append((float(sh[i]), int(cluster[i]) + base_index))
    return wid, levels


def triangulate(cx: CellComplex, winner, plane_of, wid, lifted: Lifted):
    """Triangles [(w0, w1, w2)] and their cells [c]."""
    tris, owner = [], []
    us, vs = cx.us, cx.vs
    for c, m in winner.items():
        verts = cx.cells[c]

        def centroid_vertex():
            cu, cv = cx.centroid(c)
            gu, gv, k = (0.0, 0.0, 0.0) if m is None else plane_of(m)
            return lifted.add((cu, cv), gu * cu + gv * cv + k, cx.tri[c])

        cell_tris = fan([(us[v], vs[v]) for v in verts], [wid[(c, v)] for v in verts],
                        centroid_vertex)
        tris.extend(cell_tris)
        owner.extend([c] * len(cell_tris))
    return tris, owner
