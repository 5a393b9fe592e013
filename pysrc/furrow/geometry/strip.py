"""The groove of one straight piece as lines and planes over UV.

For a piece from p0 to p1 (length L, unit tangent T, B = (-T.v, T.u) to the
left) with scales s0 -> s1 and profile points (b_k, w_k), a UV point X has
arc parameter l = T.(X - p0), offset b = B.(X - p0) and scale
s = s0 + (s1 - s0) l / L. It lies in the piece's groove iff 0 <= l <= L and
s b_0 <= b <= s b_last (straight ends: the projection parameter is in
[0, 1]). Over facet k (s b_k <= b <= s b_k+1, b_k < b_k+1) the height is

    h = s * profile(b / s) = s (w_k - m_k b_k) + m_k b,   m_k the facet slope,

which is affine in X even when the scale varies: every facet is a plane
and every boundary (the breaklines b = s b_k and the end lines) a straight
line, so the piece's groove is carved exactly by splitting convex cells.
Lines are (a, b, c) with a unit normal: value a u + b v + c, a signed
distance. Planes are (gu, gv, c): height gu u + gv v + c.

A mitred end (pieces.py) ends the strip on the joint's bisector instead of
the perpendicular, so a smooth curve's tessellation has no notches (outer
side) or overlaps (inner side): at constant scale both sides of a bisector
have the same cross-section. When the scale varies, the main strip stops at
the perpendicular on the outer side (no extrapolated scale) and a wedge
strip, the cross-section at the constant end scale (the nearest point of
the smooth curve is the joint there), fills the outer side up to the
bisector; on the inner side the two scales differ slightly along the
bisector (tiny walls, of the order of the scale's slope times the width
times the turn).
"""
import math


def _unit_line(a, b, c):
    n = math.hypot(a, b)
    return (a / n, b / n, c / n)


def _clip(poly, line):
    """Part of a convex polygon where the line's value is <= 0."""
    a, b, c = line
    out = []
    n = len(poly)
    for i in range(n):
        p, q = poly[i], poly[(i + 1) % n]
        fp, fq = a * p[0] + b * p[1] + c, a * q[0] + b * q[1] + c
        if fp <= 0:
            out.append(p)
        if (fp < 0 < fq) or (fq < 0 < fp):
            t = fp / (fp - fq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return out


class Strip:
    """One convex groove region: a profile swept along a straight frame,
    bounded by the two outer breaklines and 1-4 end half-planes.

    piece: this strip's index (members are (strip index, facet)); origin,
    T: frame (B = T turned left); L: the length the scale varies over; s0,
    ds: scale at the origin and its change over L; ends: extra half-planes
    [(a, b, c)], inside where value <= 0."""
    __slots__ = ("piece", "p0", "T", "B", "L", "s0", "ds", "bs", "ws", "first_facet",
                 "boundary", "breaklines", "planes", "vertical", "polygon", "end_segments",
                 "t_lo", "t_hi", "b_lo", "b_hi")

    def __init__(self, piece, origin, T, L, s0, ds, profile_points, first_facet, ends):
        self.piece = piece
        px, py = float(origin[0]), float(origin[1])
        tx, ty = float(T[0]), float(T[1])
        bx, by = -ty, tx
        self.p0, self.T, self.B, self.L = (px, py), (tx, ty), (bx, by), float(L)
        self.s0, self.ds = float(s0), float(ds)
        self.bs = [float(p[0]) for p in profile_points]
        self.ws = [float(p[1]) for p in profile_points]
        self.first_facet = int(first_facet)
        k_rate = self.ds / self.L
        # g_k(X) = b - s b_k = (B - b_k ds/L T).(X - p0) - b_k s0
        self.breaklines = []
        for bk in self.bs:
            a, b = bx - bk * k_rate * tx, by - bk * k_rate * ty
            self.breaklines.append(_unit_line(a, b, -(a * px + b * py) - bk * self.s0))
        g0, gl = self.breaklines[0], self.breaklines[-1]
        self.boundary = [(-g0[0], -g0[1], -g0[2]), gl] + [_unit_line(*e) for e in ends]
        self.planes = []    # per facet: (gu, gv, c) or None for a vertical facet
        self.vertical = []  # facet indices with b_k == b_k+1
        for k in range(len(self.bs) - 1):
            db = self.bs[k + 1] - self.bs[k]
            if db <= 0.0:
                self.planes.append(None)
                self.vertical.append(k)
                continue
            m = (self.ws[k + 1] - self.ws[k]) / db
            ck = self.ws[k] - m * self.bs[k]
            gu, gv = ck * k_rate * tx + m * bx, ck * k_rate * ty + m * by
            self.planes.append((gu, gv, self.s0 * ck - gu * px - gv * py))
        self._outline()

    def _outline(self):
        """The strip's polygon, its extent in the frame and its end edges."""
        reach = 4.0 * max(abs(b) for b in self.bs) * (abs(self.s0) + abs(self.ds)) + 1e-12
        px, py = self.p0
        (tx, ty), (bx, by) = self.T, self.B
        lo, hi = -reach - self.L, 2.0 * self.L + reach
        poly = [(px + l * tx + b * bx, py + l * ty + b * by)
                for l, b in ((lo, -reach), (hi, -reach), (hi, reach), (lo, reach))]
        for line in self.boundary:
            poly = _clip(poly, line)
            if not poly:
                break
        self.polygon = poly
        loc = [(tx * (u - px) + ty * (v - py), bx * (u - px) + by * (v - py)) for u, v in poly]
        self.t_lo = min((c[0] for c in loc), default=0.0)
        self.t_hi = max((c[0] for c in loc), default=0.0)
        self.b_lo = min((c[1] for c in loc), default=0.0)
        self.b_hi = max((c[1] for c in loc), default=0.0)
        self.end_segments = []  # polygon edges on end lines (the ends of the groove)
        tol = 1e-9 * (1.0 + reach + self.L)
        for i in range(len(poly)):
            p, q = poly[i], poly[(i + 1) % len(poly)]
            for a, b, c in self.boundary[2:]:
                if abs(a * p[0] + b * p[1] + c) <= tol and abs(a * q[0] + b * q[1] + c) <= tol:
                    self.end_segments.append((p, q))
                    break

    @property
    def empty(self):
        return len(self.polygon) < 3

    def inside(self, u, v, eps):
        """Is the UV point in the strip (within eps)?"""
        return all(a * u + b * v + c <= eps for a, b, c in self.boundary)

    def local(self, u, v):
        """(arc parameter l, offset b, scale s) of a UV point."""
        du, dv = u - self.p0[0], v - self.p0[1]
        l = self.T[0] * du + self.T[1] * dv
        return l, self.B[0] * du + self.B[1] * dv, self.s0 + self.ds * l / self.L


def piece_strips(index, p0, p1, s0, s1, profile_points, first_facet, m0, m1):
    """Strips of one straight piece: the main strip, and a wedge at each
    mitred end (m0 / m1: end-line normals; equal to T = perpendicular)."""
    px, py, qx, qy = float(p0[0]), float(p0[1]), float(p1[0]), float(p1[1])
    L = math.hypot(qx - px, qy - py)
    tx, ty = (qx - px) / L, (qy - py) / L
    tp, tq = tx * px + ty * py, tx * qx + ty * qy
    mitre0 = abs(float(m0[0]) * ty - float(m0[1]) * tx) > 1e-12
    mitre1 = abs(float(m1[0]) * ty - float(m1[1]) * tx) > 1e-12
    after0 = (-float(m0[0]), -float(m0[1]), float(m0[0]) * px + float(m0[1]) * py)
    before1 = (float(m1[0]), float(m1[1]), -(float(m1[0]) * qx + float(m1[1]) * qy))
    if float(s1) == float(s0):
        # Constant scale: the strip simply ends on the bisectors (no wedges needed,
        # both sides of a bisector have the same cross-section there).
        ends = [after0 if mitre0 else (-tx, -ty, tp), before1 if mitre1 else (tx, ty, -tq)]
        return [Strip(index, (px, py), (tx, ty), L, s0, 0.0, profile_points, first_facet, ends)]
    ends = [(-tx, -ty, tp), (tx, ty, -tq)]  # 0 <= l <= L
    if mitre0:
        ends.append(after0)
    if mitre1:
        ends.append(before1)
    strips = [Strip(index, (px, py), (tx, ty), L, s0, float(s1) - float(s0), profile_points,
                    first_facet, ends)]
    if mitre0:
        strips.append(Strip(index + 1, (px, py), (tx, ty), L, s0, 0.0, profile_points,
                            first_facet, [(tx, ty, -tp), after0]))      # l <= 0, after mitre
    if mitre1:
        strips.append(Strip(index + len(strips), (qx, qy), (tx, ty), L, s1, 0.0,
                            profile_points, first_facet, [(-tx, -ty, tq), before1]))
    return [s for s in strips if not s.empty]
