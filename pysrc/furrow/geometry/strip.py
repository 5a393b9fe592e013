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
"""
import math


def _unit_line(a, b, c):
    n = math.hypot(a, b)
    return (a / n, b / n, c / n)


class Strip:
    __slots__ = ("piece", "p0", "T", "B", "L", "s0", "ds", "bs", "ws", "first_facet",
                 "boundary", "breaklines", "planes", "vertical", "b_lo", "b_hi")

    def __init__(self, piece, p0, p1, s0, s1, profile_points, first_facet):
        self.piece = piece
        px, py = float(p0[0]), float(p0[1])
        dx, dy = float(p1[0]) - px, float(p1[1]) - py
        L = math.hypot(dx, dy)
        tx, ty = dx / L, dy / L
        bx, by = -ty, tx
        self.p0, self.T, self.B, self.L = (px, py), (tx, ty), (bx, by), L
        self.s0, self.ds = float(s0), float(s1) - float(s0)
        self.bs = [float(p[0]) for p in profile_points]
        self.ws = [float(p[1]) for p in profile_points]
        self.first_facet = int(first_facet)
        k_rate = self.ds / L
        # g_k(X) = b - s b_k = (B - b_k ds/L T).(X - p0) - b_k s0
        self.breaklines = []
        for bk in self.bs:
            a, b = bx - bk * k_rate * tx, by - bk * k_rate * ty
            self.breaklines.append(_unit_line(a, b, -(a * px + b * py) - bk * self.s0))
        tp = tx * px + ty * py
        # Half-planes of the strip, inside where value <= 0.
        g0, gl = self.breaklines[0], self.breaklines[-1]
        self.boundary = [
            (-g0[0], -g0[1], -g0[2]),       # b >= s b_0
            gl,                             # b <= s b_last
            (-tx, -ty, tp),                 # l >= 0
            (tx, ty, -tp - L),              # l <= L
        ]
        self.planes = []   # per facet: (gu, gv, c) or None for a vertical facet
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
        smin, smax = min(self.s0, self.s0 + self.ds), max(self.s0, self.s0 + self.ds)
        self.b_lo = min(smin * self.bs[0], smax * self.bs[0])
        self.b_hi = max(smin * self.bs[-1], smax * self.bs[-1])

    def local(self, u, v):
        """(arc parameter l, offset b, scale s) of a UV point."""
        du, dv = u - self.p0[0], v - self.p0[1]
        l = self.T[0] * du + self.T[1] * dv
        return l, self.B[0] * du + self.B[1] * dv, self.s0 + self.ds * l / self.L
