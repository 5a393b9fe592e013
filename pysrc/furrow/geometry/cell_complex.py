"""A conforming complex of convex cells in UV space.

Cells are convex polygons given as lists of vertex ids; every vertex is
shared by id, and every cell edge (u, w) is exactly an edge of the cell(s)
across it: when a split creates a vertex on an edge, the vertex is
inserted into the neighbouring cells' boundaries too (they stay convex: the
vertex is collinear). So the lifted mesh has no T-junctions (no cracks),
and a wall between two cells is found on their common edge.

Adjacency is topological (edge -> cells, by vertex id), so cells of base
triangles that overlap in UV (mirrored or stacked UV layouts) never
interact; only the splitting lines look at coordinates. Each cell keeps its
base triangle and its groove memberships (piece, facet); splits copy both.
A bounding circle per cell, in numpy arrays, and a uniform grid of buckets
(use_grid) find the cells near a piece without looking at every cell.
"""
import math

import numpy as np


def _key(a, b):
    return (a, b) if a < b else (b, a)


class CellComplex:
    def __init__(self, eps):
        self.eps = eps
        self.us, self.vs = [], []
        self.cells = []      # vertex id lists; None once split
        self.tri = []        # base triangle of each cell
        self.members = []    # tuple of (piece, facet) per cell
        self.edges = {}      # (min id, max id) -> list of live cells
        self._cap = 0
        self._cu = self._cv = self._cr = np.zeros(0)
        self._alive = np.zeros(0, bool)
        self._grid = None      # (lo u, lo v, bucket size, n): buckets of cell ids
        self._buckets = {}
        self._large = []       # cells spanning too many buckets: always candidates

    LARGE_CELL_BUCKETS = 64

    def use_grid(self, lo, hi, cell_size):
        """Index live cells (and all later ones) in square buckets of cell_size."""
        n = max(1, int(np.ceil(max(hi[0] - lo[0], hi[1] - lo[1]) / cell_size)))
        self._grid = (float(lo[0]), float(lo[1]), float(cell_size), n)
        self._buckets, self._large = {}, []
        for c in self.live_cells():
            self._register(c)

    def _bucket_range(self, ulo, vlo, uhi, vhi):
        gu, gv, size, n = self._grid
        i0 = min(n - 1, max(0, int((ulo - gu) / size)))
        i1 = min(n - 1, max(0, int((uhi - gu) / size)))
        j0 = min(n - 1, max(0, int((vlo - gv) / size)))
        j1 = min(n - 1, max(0, int((vhi - gv) / size)))
        return i0, i1, j0, j1

    def _register(self, c):
        u, v, r = self._cu[c], self._cv[c], self._cr[c]
        i0, i1, j0, j1 = self._bucket_range(u - r, v - r, u + r, v + r)
        if (i1 - i0 + 1) * (j1 - j0 + 1) > self.LARGE_CELL_BUCKETS:
            self._large.append(c)
            return
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                self._buckets.setdefault((i, j), []).append(c)

    # -- vertices and cells ----------------------------------------------------
    def add_vertex(self, u, v):
        self.us.append(u)
        self.vs.append(v)
        return len(self.us) - 1

    def add_cell(self, verts, tri, members=()):
        c = len(self.cells)
        self.cells.append(verts)
        self.tri.append(tri)
        self.members.append(tuple(members))
        n = len(verts)
        for i in range(n):
            self.edges.setdefault(_key(verts[i], verts[(i + 1) % n]), []).append(c)
        if c >= self._cap:
            self._grow()
        us, vs = self.us, self.vs
        cu = sum(us[v] for v in verts) / n
        cv = sum(vs[v] for v in verts) / n
        self._cu[c], self._cv[c] = cu, cv
        self._cr[c] = max(math.hypot(us[v] - cu, vs[v] - cv) for v in verts)
        self._alive[c] = True
        if self._grid is not None:
            self._register(c)
        return c

    def _grow(self):
        cap = max(1024, 2 * self._cap)
        for name in ("_cu", "_cv", "_cr"):
            a = np.zeros(cap)
            a[:self._cap] = getattr(self, name)[:self._cap]
            setattr(self, name, a)
        alive = np.zeros(cap, bool)
        alive[:self._cap] = self._alive[:self._cap]
        self._alive, self._cap = alive, cap

    def _kill(self, c):
        verts = self.cells[c]
        n = len(verts)
        for i in range(n):
            k = _key(verts[i], verts[(i + 1) % n])
            lst = self.edges[k]
            lst.remove(c)
            if not lst:
                del self.edges[k]
        self.cells[c] = None
        self._alive[c] = False

    def live_cells(self):
        return [c for c, v in enumerate(self.cells) if v is not None]

    def centroid(self, c):
        verts = self.cells[c]
        n = len(verts)
        return (sum(self.us[v] for v in verts) / n, sum(self.vs[v] for v in verts) / n)

    # -- queries -----------------------------------------------------------------
    def near(self, origin, t_axis, b_axis, t_range, b_range, box=None):
        """Live cells whose bounding circle meets the box t_range x b_range
        of the frame (origin, t_axis, b_axis) (orthonormal axes). box: that
        region's UV bounding box (ulo, vlo, uhi, vhi), to use the grid."""
        if self._grid is not None and box is not None:
            i0, i1, j0, j1 = self._bucket_range(*box)
            found = set(self._large)
            for i in range(i0, i1 + 1):
                for j in range(j0, j1 + 1):
                    found.update(self._buckets.get((i, j), ()))
            idx = np.fromiter(found, dtype=np.int64, count=len(found))
        else:
            idx = np.arange(len(self.cells))
        if len(idx) == 0:
            return []
        du = self._cu[idx] - origin[0]
        dv = self._cv[idx] - origin[1]
        r = self._cr[idx]
        t = du * t_axis[0] + dv * t_axis[1]
        b = du * b_axis[0] + dv * b_axis[1]
        ok = (self._alive[idx] & (t >= t_range[0] - r) & (t <= t_range[1] + r)
              & (b >= b_range[0] - r) & (b <= b_range[1] + r))
        return np.sort(idx[ok]).tolist()

    def values(self, c, line):
        a, b, k = line
        us, vs = self.us, self.vs
        return [a * us[v] + b * vs[v] + k for v in self.cells[c]]

    def outside(self, c, line):
        """True when the cell lies (within eps) on the positive side."""
        eps = -self.eps
        return all(x >= eps for x in self.values(c, line))

    # -- edits -------------------------------------------------------------------
    def insert_on_edge(self, a, b, k):
        """Put vertex k (on segment a-b) into every live cell with edge a-b."""
        key = _key(a, b)
        cells = self.edges.pop(key, [])
        for d in cells:
            verts = self.cells[d]
            i = verts.index(a)
            n = len(verts)
            if verts[(i + 1) % n] == b:
                verts.insert(i + 1, k)
            else:
                verts.insert(i, k)
            self.edges.setdefault(_key(a, k), []).append(d)
            self.edges.setdefault(_key(k, b), []).append(d)

    def split(self, c, line):
        """Split cell c by line (a, b, k): returns (negative part, positive
        part); a part is None when empty, and the cell is returned unchanged
        when the line does not cross it (vertices within eps count as on it)."""
        eps = self.eps
        verts = self.cells[c]
        vals = self.values(c, line)
        if min(vals) >= -eps:
            return None, c
        if max(vals) <= eps:
            return c, None
        us, vs = self.us, self.vs
        neg, pos, cuts = [], [], []
        n = len(verts)
        for i in range(n):
            v, fv = verts[i], vals[i]
            j = (i + 1) % n
            w, fw = verts[j], vals[j]
            if fv <= eps:
                neg.append(v)
            if fv >= -eps:
                pos.append(v)
            if (fv < -eps and fw > eps) or (fv > eps and fw < -eps):
                t = fv / (fv - fw)
                k = self.add_vertex(us[v] + t * (us[w] - us[v]), vs[v] + t * (vs[w] - vs[v]))
                neg.append(k)
                pos.append(k)
                cuts.append((v, w, k))
        tri, members = self.tri[c], self.members[c]
        self._kill(c)
        for v, w, k in cuts:
            self.insert_on_edge(v, w, k)
        return self.add_cell(neg, tri, members), self.add_cell(pos, tri, members)

    def add_member(self, c, member):
        self.members[c] = self.members[c] + (member,)
