"""furrow bench kernel: the per-footprint kernel's rate by grooves per footprint.

Synthetic periodic runs, no stage: UV [0, 1]^2 carries COUNT identical V
grooves along v, 1/COUNT apart (half a pitch wide, a quarter deep), as one
procedural array. Each row's footprints are pixel-like parallelograms
centred at seeded random points of [0.25, 0.75]^2, 2 pitches tall along the
grooves and G pitches wide across them, so that they cover G grooves; seen
60 degrees from the normal across the grooves (masking) and lit by one
light 45 degrees off the other side (shadowing), default effects, as a
render calls evaluateFootprint (4.1 to 4.4) per grooved pixel sample. The
footprints are evaluated once untimed, so every thread's scratch has grown
and the timed pass allocates nothing; then timed over enough footprints to
last about --seconds. Footprints/s is footprints / timed seconds; the
found counts are deterministic (the same for any --threads). The run is
integrated once per period (docs/grooves.md, cost per footprint);
--copy-by-copy times the copy-by-copy path it is tested against.
"""
import argparse
import math
import os
import time

import numpy as np

from .contract import integer, real
from .outputs import publish_json

COUNT = 4096
GROOVES = (1, 2, 10, 100, 1000)
VIEW_DEG, LIGHT_DEG = 60.0, 45.0


def _surface():
    """A core scene holding the periodic run (one array of COUNT grooves)."""
    from . import _core  # here: every command's parser imports this module
    scene = _core.Scene()
    pitch = 1.0 / COUNT
    profile = np.array([(-pitch / 4, 0.0), (0.0, -pitch / 4), (pitch / 4, 0.0)])
    template = np.array([(pitch / 2, 0.0), (pitch / 2, 1.0)])
    surface = _core.add_groove_surface(
        scene, profile, np.array([3], np.int32), np.full(2, -1, np.int32), template,
        np.array([2], np.int32), np.zeros(1, np.int32), np.ones(2), np.zeros(1, np.int32),
        np.zeros(1, np.int32), array_templates=np.zeros(1, np.int32),
        array_counts=np.array([COUNT], np.int32), array_directions=np.array([(1.0, 0.0)]),
        array_pitches=np.array([pitch]), array_phases=np.zeros(1),
        copy_scales=np.ones(COUNT), copy_profiles=np.zeros(COUNT, np.int32))
    return scene, surface


def _footprints(grooves: int, n: int, seed: int) -> np.ndarray:
    """n rows (F.u F.v A1.u A1.v A2.u A2.v) covering `grooves` pitches across."""
    rng = np.random.default_rng(seed)
    fp = np.zeros((n, 6))
    fp[:, :2] = 0.25 + 0.5 * rng.random((n, 2))
    fp[:, 2] = 0.5 * grooves / COUNT
    fp[:, 5] = 1.0 / COUNT
    return fp


def _directions():
    view, light = math.radians(VIEW_DEG), math.radians(LIGHT_DEG)
    return [math.sin(view), 0.0, math.cos(view)], [[-math.sin(light), 0.0, math.cos(light)]]


def kernel_bench(grooves=GROOVES, threads=0, seconds=0.5, seed=0, copy_by_copy=False) -> dict:
    """One row per grooves-per-footprint value: footprints/s of the kernel."""
    from . import _core
    scene, surface = _surface()
    _core.set_groove_settings(scene, periodic_runs=not copy_by_copy)
    E, L = _directions()
    rows = []
    for g in grooves:
        probe = _footprints(g, 2000, seed)
        t, _, _ = _core.kernel_rate(scene, surface, probe, E, L, threads=threads, warm_up=True)
        n = int(min(4_000_000, max(2000, len(probe) / max(t, 1e-9) * seconds)))
        fp = _footprints(g, n, seed)
        t, with_grooves, found = _core.kernel_rate(scene, surface, fp, E, L, threads=threads,
                                                   warm_up=True)
        rows.append({
            "grooves_per_footprint": g,
            "grooves_found_mean": found / max(with_grooves, 1),
            "footprints": n,
            "footprints_with_grooves": with_grooves,
            "seconds": t,
            "footprints_per_second": n / t,
            "ns_per_footprint": 1e9 * t / n,
        })
    return {
        "threads": threads or len(os.sched_getaffinity(0)),
        "periodic_run": {"grooves": COUNT, "pitch_uv": 1.0 / COUNT, "profile": "V",
                         "view_deg": VIEW_DEG, "light_deg": LIGHT_DEG,
                         "integrated": "copy by copy" if copy_by_copy else "once per period"},
        "rows": rows,
        "measured_at": time.strftime("%Y-%m-%d %H:%M:%S"),
    }


def format_table(r: dict) -> str:
    lines = [f"per-footprint kernel, periodic run of {r['periodic_run']['grooves']} V grooves "
             f"({r['periodic_run']['integrated']}), {r['threads']} threads",
             f"{'grooves/fp':>10} {'found':>8} {'footprints':>11} {'seconds':>8} "
             f"{'M fp/s':>8} {'ns/fp':>9}"]
    for row in r["rows"]:
        lines.append(f"{row['grooves_per_footprint']:>10} {row['grooves_found_mean']:>8.1f} "
                     f"{row['footprints']:>11} {row['seconds']:>8.3f} "
                     f"{row['footprints_per_second'] / 1e6:>8.2f} {row['ns_per_footprint']:>9.0f}")
    return "\n".join(lines)


def add_kernel_parser(kinds):
    p = kinds.add_parser("kernel", help="per-footprint kernel rate by grooves per footprint",
                         description=__doc__,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--grooves", type=integer(1, COUNT // 2), nargs="+", default=list(GROOVES),
                   metavar="G", help="grooves per footprint, one row each, 1 to "
                   f"{COUNT // 2} (default: 1 2 10 100 1000)")
    p.add_argument("--threads", type=integer(0, 1024), default=0,
                   help="worker threads (default 0: all cores)")
    p.add_argument("--seconds", type=real(0, 600, lo_open=True), default=0.5,
                   help="timed seconds per row, about (default 0.5)")
    p.add_argument("--seed", type=integer(0, 2 ** 32 - 1), default=0,
                   help="footprint centres' seed (default 0)")
    p.add_argument("--copy-by-copy", action="store_true",
                   help="evaluate the run's copies one by one (the exact reference of the "
                   "once-per-period integration)")
    p.add_argument("--out", metavar="FILE.json", help="also write the figures as JSON")
    p.set_defaults(func=_run_kernel)


def _run_kernel(args) -> int:
    r = kernel_bench(tuple(args.grooves), args.threads, args.seconds, args.seed, args.copy_by_copy)
    print(format_table(r))
    if args.out:
        publish_json(args.out, r)
    return 0
