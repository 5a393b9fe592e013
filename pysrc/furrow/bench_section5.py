"""furrow bench section5: what a footprint on the polygon path (paper
section 5) costs against one holding the same number of parallel grooves
(section 4), the kernel alone (issue 9, acceptance 3).

Two surfaces of stages/fig15.usda's joint profile (a U groove 0.01 UV wide
and 0.004 deep, 6 facets): N grooves through one point (a crossing of N
pieces, so every footprint there takes the polygon path) and N parallel
grooves side by side within the footprint (one unified cross-section).
The same footprints on both, pixel-sized parallelograms seen from fig15's
kind of view (theta 70 degrees) and lit by its sun, centred near the
crossing point; a sample of them is first checked to be on the intended
path. The
kernel alone, one thread, the best of --repeats: microseconds per
footprint on each surface and their ratio (the acceptance asks <= 6). The
crossing is timed twice: measured by polygons (the default) and by the
paper's two segments (5.6, furrow:section5Footprint = segments).
"""
import argparse
import math
import time

import numpy as np

from .errors import FurrowError
from .outputs import publish_json
from .patterns import u_profile

PROFILE = u_profile(0.01, 0.004, n=6)  # stages/fig15.usda's joint
VIEW_THETA = math.radians(70.0)
E = [0.0, -math.sin(VIEW_THETA), math.cos(VIEW_THETA)]  # the camera towards -v, as in fig15
SUN = [[0.723, 0.507, 0.469]]  # fig15's sun (rotateXYZ 62, 0, 125: 28 degrees up)
SAMPLE = 500  # footprints checked for their path


def _surface(paths, section5_footprint="polygon"):
    from . import _core
    scene = _core.Scene()
    _core.set_groove_settings(scene, section5_footprint=section5_footprint)
    pts = np.concatenate([np.asarray(p, float) for p in paths])
    n = len(paths)
    _core.add_groove_surface(
        scene, PROFILE, [len(PROFILE)], np.full(len(PROFILE) - 1, -1, np.int32), pts,
        [len(p) for p in paths], np.zeros(n, np.int32), np.ones(len(pts)),
        np.zeros(n, np.int32), np.zeros(n, np.int32))
    return scene


def _crossing(n):
    """n straight grooves through (0.5, 0.5), evenly turned."""
    angles = np.pi * np.arange(n) / n + 0.1
    return [[(0.5 - 0.4 * math.cos(a), 0.5 - 0.4 * math.sin(a)),
             (0.5 + 0.4 * math.cos(a), 0.5 + 0.4 * math.sin(a))] for a in angles]


def _parallel(n, half):
    """n grooves along v, side by side within a footprint of half-width `half`."""
    us = 0.5 + half * (np.arange(n) - 0.5 * (n - 1)) / max(n, 1)
    return [[(u, 0.1), (u, 0.9)] for u in us]


def _footprints(count, half, seed=0):
    """Rows F.u F.v A1.u A1.v A2.u A2.v: one pixel's footprint (half-axes
    `half` across, stretched by 1 / cos(theta) along the view), centres
    within a quarter groove width of the crossing point."""
    rng = np.random.default_rng(seed)
    fp = np.zeros((count, 6))
    fp[:, :2] = 0.5 + rng.uniform(-0.0025, 0.0025, (count, 2))
    fp[:, 2] = half
    fp[:, 5] = half / math.cos(VIEW_THETA)
    return fp


def _on_polygons(scene, fp):
    """How many of the first SAMPLE footprints take the polygon path, and
    the mean grooves their 4.1 boxes find."""
    from . import _core
    polygons, grooves = 0, 0
    fp = fp[:SAMPLE]
    for row in fp:
        r = _core.evaluate_footprint(scene, 0, list(row[:2]), list(row[2:4]), list(row[4:]),
                                     E, SUN)
        if r is not None:
            polygons += int(r["section5_footprints"])
            grooves += int(r["grooves_found"])
    return polygons, grooves / len(fp)


def _microseconds(scene, fp, repeats):
    from . import _core
    best = min(_core.kernel_rate(scene, 0, fp, E, SUN, threads=1)[0] for _ in range(repeats))
    return 1e6 * best / len(fp)


def section5_cost(grooves=2, footprints=20000, half=0.002, repeats=5) -> dict:
    fp = _footprints(footprints, half)
    crossing, parallel = _surface(_crossing(grooves)), _surface(_parallel(grooves, half))
    segments = _surface(_crossing(grooves), "segments")
    p_cross, g_cross = _on_polygons(crossing, fp)
    p_par, g_par = _on_polygons(parallel, fp)
    us_cross = _microseconds(crossing, fp, repeats)
    us_seg = _microseconds(segments, fp, repeats)
    us_par = _microseconds(parallel, fp, repeats)
    return {
        "grooves": grooves,
        "footprints": footprints,
        "footprint_half_width": half,
        "threads": 1,
        "crossing": {"us_per_footprint": us_cross, "polygon_path": p_cross,
                     "mean_grooves_found": g_cross},
        "crossing_segments": {"us_per_footprint": us_seg,
                              "ratio_to_polygons": us_seg / us_cross},
        "parallel": {"us_per_footprint": us_par, "polygon_path": p_par,
                     "mean_grooves_found": g_par},
        "ratio": us_cross / us_par,
        "segments_ratio": us_seg / us_par,
        "target_ratio": 6.0,
        "measured_at": time.strftime("%Y-%m-%d %H:%M:%S"),
    }


def add_section5_parser(kinds):
    p = kinds.add_parser("section5", help="per-footprint cost of the polygon path (section 5), "
                         "and of its two-segment alternative, against parallel grooves "
                         "(section 4)", description=__doc__,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--grooves", type=int, default=2, metavar="N",
                   help="grooves in each footprint (default 2: a plain crossing)")
    p.add_argument("--footprints", type=int, default=20000, metavar="N",
                   help="footprints timed on each surface (default 20000)")
    p.add_argument("--repeats", type=int, default=5,
                   help="timings per surface; the fastest counts (default 5)")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    p.set_defaults(func=_run_section5)


def _run_section5(args) -> int:
    if args.grooves < 2 or args.footprints < 1:
        raise FurrowError("--grooves must be at least 2 and --footprints at least 1")
    r = section5_cost(args.grooves, args.footprints, repeats=max(1, args.repeats))
    c, p, s = r["crossing"], r["parallel"], r["crossing_segments"]
    n = min(SAMPLE, r["footprints"])
    print(f"furrow bench section5: {r['grooves']} grooves per footprint, {r['footprints']} "
          f"footprints, 1 thread (kernel only)\n"
          f"  crossing: {c['us_per_footprint']:.2f} us per footprint (polygon path "
          f"{c['polygon_path']}/{n} sampled, {c['mean_grooves_found']:.1f} grooves found)\n"
          f"  crossing by segments: {s['us_per_footprint']:.2f} us per footprint "
          f"({s['ratio_to_polygons']:.2f}x the polygons)\n"
          f"  parallel: {p['us_per_footprint']:.2f} us per footprint (polygon path "
          f"{p['polygon_path']}/{n} sampled, {p['mean_grooves_found']:.1f} grooves found)\n"
          f"  ratio {r['ratio']:.1f}x (target <= {r['target_ratio']:.0f}x), by segments "
          f"{r['segments_ratio']:.1f}x")
    if args.json:
        publish_json(args.json, r)
    return 0
