"""Groove pattern and cross-section helpers.

Pattern functions return a Pattern: groove paths in UV units (one (N, 2)
numpy array of (u, v) vertices per path) with the curve type and wrap that a
GrooveSet needs to interpret them (paper section 3, figure 2a). Profile
functions return (N, 2) arrays of cross-section vertices (b, w) in UV units
for define_profile (paper section 3, figure 3): b across the path (positive
= left of the direction of travel), w along the surface normal (negative =
into the surface). author_pattern writes a pattern and its profile to a stage.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt
from pxr import Usd

from .authoring import GrooveArray, PrimRef, _prim_path, define_groove_set, define_profile

Bounds = Tuple[Tuple[float, float], Tuple[float, float]]
UNIT_SQUARE: Bounds = ((0.0, 0.0), (1.0, 1.0))

# Control-point distance, per unit radius, of a quarter circle as one cubic
# Bezier: the midpoint lies on the circle, the largest radial error is 2.7e-4.
BEZIER_CIRCLE_KAPPA = 4.0 / 3.0 * (math.sqrt(2.0) - 1.0)

__all__ = [
    "BEZIER_CIRCLE_KAPPA", "Pattern", "UNIT_SQUARE", "asymmetric_profile", "author_pattern",
    "circles", "parallel", "ridge_profile", "scratches", "square_profile", "tiles",
    "u_profile", "v_profile",
]


@dataclasses.dataclass(frozen=True)
class Pattern:
    """Groove paths plus how a GrooveSet must read them.

    paths: one (N_i, 2) float64 array of (u, v) vertices per groove, UV units.
    type: GrooveSet type, "linear" or "bezier".
    wrap: GrooveSet wrap, "nonperiodic" or "periodic".
    arrays: procedural families, (template path, GrooveArray) pairs, each
        written as its own GrooveSet before the set of `paths` (when any).
    """

    paths: list
    type: str = "linear"
    wrap: str = "nonperiodic"
    arrays: tuple = ()

    @property
    def groove_count(self) -> int:
        return len(self.paths) + sum(a.count for _, a in self.arrays)

    def explicit(self) -> "Pattern":
        """The same grooves as explicit paths, in the order of the sets
        author_pattern writes (the arrays' copies first)."""
        copies = [p for template, a in self.arrays for p in a.copies(template)]
        return Pattern(copies + list(self.paths), self.type, self.wrap)


# --------------------------------------------------------------------------
# Patterns
# --------------------------------------------------------------------------

def parallel(
    count: int,
    angle_deg: float = 0.0,
    spacing: Optional[float] = None,
    *,
    length: Optional[float] = None,
    bounds: Bounds = UNIT_SQUARE,
    array: bool = False,
) -> Pattern:
    """Evenly spaced straight grooves at an angle over a UV rectangle.

    Args:
        count: number of grooves, >= 1.
        angle_deg: direction of travel in degrees, counter-clockwise from +u.
        spacing: distance between neighbouring grooves across them, UV
            units. None = the rectangle's width across the grooves divided by
            count (grooves centred in equal bands).
        length: None = each groove is clipped to the rectangle; a number =
            every groove has this UV length, centred on the line through the
            rectangle's centre perpendicular to the grooves (not clipped).
        bounds: ((u0, v0), (u1, v1)) rectangle, default the unit square.
        array: a procedural array (one template, count copies `spacing`
            apart along B) whenever the grooves are translated copies of
            one another (a given length, or an angle at which the rectangle
            clips them all to one length); explicit paths otherwise.

    Grooves are ordered along B, i.e. from right to left of the direction of
    travel, symmetrically about the rectangle's centre.
    """
    count = _positive_int(count, "count")
    lo, hi = _bounds(bounds)
    theta = math.radians(_finite(angle_deg, "angle_deg"))
    tangent = np.array([math.cos(theta), math.sin(theta)])
    binormal = np.array([-tangent[1], tangent[0]])
    half_width = 0.5 * float(np.abs(binormal) @ (hi - lo))  # rectangle half extent along B
    if spacing is None:
        spacing = 2.0 * half_width / count
    spacing = _positive(spacing, "spacing")
    offsets = (np.arange(count) - 0.5 * (count - 1)) * spacing
    feet = 0.5 * (lo + hi) + offsets[:, None] * binormal
    if length is None:
        if offsets[-1] >= half_width:
            raise ValueError(f"{count} grooves {spacing:g} apart span {offsets[-1] * 2:g} across; "
                             f"the rectangle is only {half_width * 2:g} wide across them at "
                             f"{angle_deg:g} degrees")
        s0, s1 = _clip_lines(feet, tangent, lo, hi)
    else:
        half = 0.5 * _positive(length, "length")
        s0, s1 = np.full(count, -half), np.full(count, half)
    starts = feet + s0[:, None] * tangent
    ends = feet + s1[:, None] * tangent
    paths = list(np.stack([starts, ends], axis=1))
    # Translated copies when every groove has the same ends along the
    # tangent (to rounding: at 90 degrees cos is 6e-17, not 0).
    same = 1e-12 * float(np.max(hi - lo))
    if array and np.ptp(s0) <= same and np.ptp(s1) <= same:
        return Pattern([], arrays=((paths[0], GrooveArray(count, spacing, tuple(binormal))),))
    return Pattern(paths)


def tiles(
    nu: int,
    nv: int,
    brick_offset: float = 0.0,
    *,
    bounds: Bounds = UNIT_SQUARE,
    border: bool = False,
    array: bool = False,
) -> Pattern:
    """Joints of a grid of nu x nv tiles: perpendicular straight grooves.

    Horizontal joints (travelling +u) run across the whole rectangle. With
    brick_offset = 0 the vertical joints (travelling +v) do too; otherwise
    each row of tiles gets its own short vertical joints, those of odd rows
    shifted by brick_offset * tile width (0.5 = running bond), and they end
    on the horizontal joints.

    Args:
        nu, nv: tiles along u and v, >= 1.
        brick_offset: shift of odd rows in tile widths, 0 <= offset < 1.
        bounds: ((u0, v0), (u1, v1)) rectangle, default the unit square.
        border: also groove the rectangle's outline. With groove:uvWrap
            repeat, leave it False and note that the seam at u, v = 0 (= 1)
            then has no joint.
        array: the horizontal joints as one procedural array (bottom to
            top), and the vertical ones too unless brick_offset is set
            (brick joints stay explicit paths).

    Returns horizontal joints (bottom to top), then vertical ones (left to
    right; brick bonds: the outline's two, then row by row).
    """
    nu, nv = _positive_int(nu, "nu"), _positive_int(nv, "nv")
    brick_offset = _finite(brick_offset, "brick_offset")
    if not 0.0 <= brick_offset < 1.0:
        raise ValueError(f"brick_offset must be in [0, 1) tile widths, got {brick_offset:g}")
    lo, hi = _bounds(bounds)
    horizontal = _lines_along_u(_joints(nv, lo[1], hi[1], border), lo[0], hi[0])
    if brick_offset == 0.0:
        vertical = _lines_along_v(_joints(nu, lo[0], hi[0], border), lo[1], hi[1])
    else:
        outline = _lines_along_v(np.array([lo[0], hi[0]]), lo[1], hi[1]) if border else []
        vertical = outline + _brick_joints(nu, nv, brick_offset, lo, hi)
    if not array:
        return Pattern(horizontal + vertical)
    families = [_as_array(horizontal, (0.0, 1.0))]
    if brick_offset == 0.0:
        families.append(_as_array(vertical, (1.0, 0.0)))
        vertical = []
    return Pattern(vertical, arrays=tuple(f for f in families if f is not None))


def circles(
    count: int,
    r_min: float,
    r_max: float,
    *,
    center: Sequence[float] = (0.5, 0.5),
    segments: Optional[int] = None,
) -> Pattern:
    """Concentric closed grooves, like the spiral of a vinyl record.

    Args:
        count: number of circles, >= 1; radii are evenly spaced from r_min
            to r_max (count = 1: r_min).
        r_min, r_max: radii in UV units, 0 < r_min <= r_max.
        center: (u, v) centre in UV units.
        segments: None = each circle is a periodic cubic Bezier of 4
            quarter arcs (12 vertices; the 4 end vertices lie exactly on the
            circle, the curve within 2.7e-4 * r of it); an int >= 3 = a
            periodic polyline of that many vertices on the circle.

    Circles run counter-clockwise, so B points toward the centre.
    """
    count = _positive_int(count, "count")
    r_min, r_max = _positive(r_min, "r_min"), _positive(r_max, "r_max")
    if r_min > r_max:
        raise ValueError(f"r_min ({r_min:g}) must be <= r_max ({r_max:g})")
    centre = _point(center, "center")
    if segments is None:
        unit, curve_type = _unit_bezier_circle(), "bezier"
    else:
        segments = _positive_int(segments, "segments", minimum=3)
        angles = 2.0 * np.pi * np.arange(segments) / segments
        unit, curve_type = np.stack([np.cos(angles), np.sin(angles)], -1), "linear"
    radii = np.linspace(r_min, r_max, count)
    return Pattern(list(centre + radii[:, None, None] * unit), curve_type, "periodic")


def scratches(
    count: int,
    seed: int,
    *,
    length: Tuple[float, float] = (0.05, 0.3),
    bends: Tuple[int, int] = (0, 3),
    max_bend_deg: float = 20.0,
    bounds: Bounds = UNIT_SQUARE,
) -> Pattern:
    """Random scratches: polylines with a few bends, deterministic per seed.

    Each scratch starts at a uniformly random point of the rectangle, heads
    in a uniformly random direction and has a uniformly random total length;
    it is split into (bends + 1) equal segments, turning by a uniformly
    random angle in [-max_bend_deg, max_bend_deg] at each bend. Scratches may
    leave the rectangle.

    Args:
        count: number of scratches, >= 1.
        seed: seed of the numpy Generator (int >= 0); equal seeds give equal
            scratches.
        length: (min, max) total length in UV units, 0 < min <= max.
        bends: (min, max) number of bends per scratch, 0 <= min <= max.
        max_bend_deg: largest turn at a bend in degrees, [0, 180).
        bounds: ((u0, v0), (u1, v1)) rectangle of the start points.
    """
    count = _positive_int(count, "count")
    seed = _positive_int(seed, "seed", minimum=0)
    len_min, len_max = _ordered_pair(length, "length", _positive)
    bend_min, bend_max = _ordered_pair(bends, "bends", lambda x, what: _positive_int(x, what, minimum=0))
    max_bend = _finite(max_bend_deg, "max_bend_deg")
    if not 0.0 <= max_bend < 180.0:
        raise ValueError(f"max_bend_deg must be in [0, 180), got {max_bend:g}")
    lo, hi = _bounds(bounds)

    rng = np.random.default_rng(seed)
    starts = rng.uniform(lo, hi, size=(count, 2))
    headings = rng.uniform(0.0, 2.0 * np.pi, size=count)
    lengths = rng.uniform(len_min, len_max, size=count)
    segs = rng.integers(bend_min, bend_max, endpoint=True, size=count) + 1
    turns = rng.uniform(-1.0, 1.0, size=int(segs.sum())) * math.radians(max_bend)

    first = np.cumsum(segs) - segs  # index of each scratch's first segment
    turns[first] = 0.0
    heading = np.repeat(headings, segs) + _grouped_cumsum(turns, first, segs)
    steps = np.repeat(lengths / segs, segs)[:, None] * np.stack([np.cos(heading), np.sin(heading)], -1)
    vertices = np.repeat(starts, segs, axis=0) + _grouped_cumsum(steps, first, segs)
    vertices = np.insert(vertices, first, starts, axis=0)
    return Pattern(np.split(vertices, np.cumsum(segs + 1)[:-1]))


# --------------------------------------------------------------------------
# Profiles (b, w) in UV units
# --------------------------------------------------------------------------

def v_profile(width: float, depth: float) -> np.ndarray:
    """V-shaped groove: 2 facets meeting at depth on the path."""
    half, d = 0.5 * _positive(width, "width"), _positive(depth, "depth")
    return np.array([[-half, 0.0], [0.0, -d], [half, 0.0]])


def u_profile(width: float, depth: float, n: int = 8) -> np.ndarray:
    """Rounded groove: half an ellipse (width x depth) in n facets."""
    half, d = 0.5 * _positive(width, "width"), _positive(depth, "depth")
    t = np.linspace(0.0, np.pi, _positive_int(n, "n", minimum=2) + 1)
    points = np.stack([-half * np.cos(t), -d * np.sin(t)], -1)
    points[[0, -1], 1] = 0.0  # sin(pi) is not exactly 0
    return points


def square_profile(width: float, depth: float) -> np.ndarray:
    """Rectangular groove: vertical walls (repeated b) and a flat floor."""
    half, d = 0.5 * _positive(width, "width"), _positive(depth, "depth")
    return np.array([[-half, 0.0], [-half, -d], [half, -d], [half, 0.0]])


def ridge_profile(width: float, height: float) -> np.ndarray:
    """Protruding triangular ridge of the given height above the surface."""
    half, h = 0.5 * _positive(width, "width"), _positive(height, "height")
    return np.array([[-half, 0.0], [0.0, h], [half, 0.0]])


def asymmetric_profile(width: float, depth: float, apex: float = 0.25) -> np.ndarray:
    """V groove whose deepest point sits at `apex` of the width (0..1 from
    the right edge b = -width/2), like a scratch cut by a tilted tool."""
    half, d = 0.5 * _positive(width, "width"), _positive(depth, "depth")
    apex = _finite(apex, "apex")
    if not 0.0 < apex < 1.0:
        raise ValueError(f"apex must be strictly between 0 and 1, got {apex:g}")
    return np.array([[-half, 0.0], [(2.0 * apex - 1.0) * half, -d], [half, 0.0]])


# --------------------------------------------------------------------------
# Authoring
# --------------------------------------------------------------------------

def author_pattern(
    stage: Usd.Stage,
    set_path: PrimRef,
    pattern: Pattern,
    profile: npt.ArrayLike,
    *,
    profile_path: Optional[PrimRef] = None,
    materials: Sequence[PrimRef] = (),
    facet_material_indices: Optional[npt.ArrayLike] = None,
) -> list:
    """Define the GrooveSets of `pattern` sweeping one new GrooveProfile:
    one per procedural array, then one for the explicit paths (if any); the
    first is set_path, the others set_path's name with _1, _2, ...

    The profile (points (b, w) in UV units, see define_profile) is defined at
    profile_path, default the sibling "<set name>Profile". Returns the
    GrooveSet prims; apply them to a mesh with apply_groove_surface.
    """
    set_path = _prim_path(set_path)
    if profile_path is None:
        profile_path = set_path.GetParentPath().AppendChild(set_path.name + "Profile")
    profile_prim = define_profile(stage, profile_path, profile, materials, facet_material_indices)
    sets = [([template], array) for template, array in pattern.arrays]
    if pattern.paths or not sets:
        sets.append((pattern.paths, None))
    names = [set_path] + [set_path.GetParentPath().AppendChild(f"{set_path.name}_{i}")
                          for i in range(1, len(sets))]
    return [define_groove_set(stage, name, paths, [profile_prim], type=pattern.type,
                              wrap=pattern.wrap, array=array)
            for name, (paths, array) in zip(names, sets)]


# --------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------

def _clip_lines(feet: np.ndarray, tangent: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """Parameters (s0, s1) where lines feet + s * tangent cross the rectangle."""
    moving = tangent != 0.0
    # Lines (nearly) parallel to an axis give inf/nan here; masked or harmless below.
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        a, b = (lo - feet) / tangent, (hi - feet) / tangent
    s0 = np.where(moving, np.minimum(a, b), -np.inf).max(axis=1)
    s1 = np.where(moving, np.maximum(a, b), np.inf).min(axis=1)
    return s0, s1


def _as_array(lines: list, direction) -> Optional[tuple]:
    """(template, GrooveArray) of evenly spaced lines stepping along the
    axis `direction`, or None when there are none."""
    if not lines:
        return None
    axis = int(direction[0] == 0.0)  # the coordinate the copies step along
    first = lines[0][0][axis]
    pitch = (lines[-1][0][axis] - first) / (len(lines) - 1) if len(lines) > 1 else 1.0
    return lines[0], GrooveArray(len(lines), pitch, direction)


def _brick_joints(nu: int, nv: int, offset: float, lo: np.ndarray, hi: np.ndarray) -> list:
    """Vertical joints of each row of tiles, strictly inside the rectangle."""
    k = np.arange(-1, nu + 1)[None, :] + (np.arange(nv) % 2)[:, None] * offset  # in tile widths
    rows, cols = np.nonzero((k > 0) & (k < nu))
    u = lo[0] + k[rows, cols] * (hi[0] - lo[0]) / nu
    row_edges = np.linspace(lo[1], hi[1], nv + 1)
    return _segments(np.stack([u, row_edges[rows]], -1), np.stack([u, row_edges[rows + 1]], -1))


def _joints(n: int, lo: float, hi: float, border: bool) -> np.ndarray:
    """Coordinates of the joints between n tiles spanning [lo, hi]."""
    edges = np.linspace(lo, hi, n + 1)
    return edges if border else edges[1:-1]


def _lines_along_u(v: np.ndarray, u0: float, u1: float) -> list:
    return _segments(np.stack([np.full_like(v, u0), v], -1), np.stack([np.full_like(v, u1), v], -1))


def _lines_along_v(u: np.ndarray, v0: float, v1: float) -> list:
    return _segments(np.stack([u, np.full_like(u, v0)], -1), np.stack([u, np.full_like(u, v1)], -1))


def _segments(starts: np.ndarray, ends: np.ndarray) -> list:
    return list(np.stack([starts, ends], axis=1))


def _unit_bezier_circle() -> np.ndarray:
    """12 vertices of a periodic cubic Bezier unit circle, counter-clockwise."""
    anchors = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    tangents = np.stack([-anchors[:, 1], anchors[:, 0]], -1)
    following = np.roll(anchors, -1, axis=0) - BEZIER_CIRCLE_KAPPA * np.roll(tangents, -1, axis=0)
    return np.stack([anchors, anchors + BEZIER_CIRCLE_KAPPA * tangents, following], 1).reshape(12, 2)


def _grouped_cumsum(values: np.ndarray, first: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Inclusive cumulative sum restarting at each group (groups contiguous)."""
    total = np.cumsum(values, axis=0)
    before = total[first] - values[first]
    return total - np.repeat(before, sizes, axis=0)


def _finite(value, what: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} must be a number, got {value!r}") from exc
    if not math.isfinite(number):
        raise ValueError(f"{what} must be finite, got {value!r}")
    return number


def _positive(value, what: str) -> float:
    number = _finite(value, what)
    if number <= 0.0:
        raise ValueError(f"{what} must be > 0 (UV units), got {number:g}")
    return number


def _positive_int(value, what: str, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{what} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _ordered_pair(pair, what: str, check) -> Tuple:
    try:
        a, b = pair
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} must be a (min, max) pair, got {pair!r}") from exc
    a, b = check(a, f"{what} min"), check(b, f"{what} max")
    if a > b:
        raise ValueError(f"{what} min ({a:g}) must be <= max ({b:g})")
    return a, b


def _point(value, what: str) -> np.ndarray:
    try:
        u, v = value
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} must be a (u, v) pair, got {value!r}") from exc
    return np.array([_finite(u, f"{what} u"), _finite(v, f"{what} v")])


def _bounds(bounds: Bounds) -> Tuple[np.ndarray, np.ndarray]:
    try:
        lo_value, hi_value = bounds
    except (TypeError, ValueError) as exc:
        raise ValueError(f"bounds must be ((u0, v0), (u1, v1)), got {bounds!r}") from exc
    lo, hi = _point(lo_value, "bounds min"), _point(hi_value, "bounds max")
    if (hi <= lo).any():
        raise ValueError(f"bounds max ({hi[0]:g}, {hi[1]:g}) must exceed bounds min "
                         f"({lo[0]:g}, {lo[1]:g}) in u and v")
    return lo, hi
