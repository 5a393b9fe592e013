"""furrow bench overhead: what grooves cost over the plain surface.

Renders a stage twice in one run, as authored and with GrooveSurfaceAPI
removed (in the session layer, the files are untouched), and reports the
ratio of render_seconds; next to it the raw Embree primary-ray rate of the
plain stage (intersection only) and the per-footprint kernel's rate on
pixel-sized footprints over the grooved region.
"""
import argparse
import math
import time

import numpy as np
from pxr import Usd

from .errors import FurrowError
from .interrupts import run_interruptible
from .outputs import publish_json
from .stage_io import open_stage


def _without_grooves(stage: Usd.Stage) -> int:
    removed = 0
    with Usd.EditContext(stage, stage.GetSessionLayer()):
        for prim in stage.Traverse():
            if prim.HasAPI("GrooveSurfaceAPI"):
                prim.RemoveAPI("GrooveSurfaceAPI")
                removed += 1
    return removed


def _best_render(scene, res, threads, repeats) -> dict:
    """The statistics of the fastest of `repeats` renders."""
    from . import _core  # here, not at the top: every command's parser imports this module
    runs = [run_interruptible(_core.render, scene.core, *res, threads=threads)[1]
            for _ in range(repeats)]
    return min(runs, key=lambda st: st["render_seconds"])


def _kernel_rate(scene, res, threads):
    """Footprints/s of the kernel alone: one pixel-sized footprint per pixel
    over UV [0, 1]^2, seen 60 degrees from the normal, one light."""
    from . import _core
    w, h = res
    u, v = np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h)
    fp = np.zeros((w * h, 6))
    fp[:, 0], fp[:, 1] = u.ravel(), v.ravel()
    fp[:, 2], fp[:, 5] = 0.5 / w, 0.5 / h / math.cos(math.radians(60.0))
    E = [math.sin(math.radians(60.0)), 0.0, math.cos(math.radians(60.0))]
    L = [[-0.5, 0.3, 0.8]]
    seconds, with_grooves, _ = _core.kernel_rate(scene.core, 0, fp, E, L, threads=threads)
    return len(fp) / seconds, with_grooves


def overhead(stage_path, res=(1024, 1024), threads=0, repeats=3) -> dict:
    from . import _core
    from .delegate import SceneDelegate
    plain_stage = open_stage(stage_path)
    if _without_grooves(plain_stage) == 0:
        raise FurrowError("no mesh has GrooveSurfaceAPI", file=str(stage_path))
    plain = SceneDelegate(plain_stage).translate(resolution=res)
    grooved = SceneDelegate(open_stage(stage_path)).translate(resolution=res)
    stats = _best_render(grooved, res, threads, repeats)
    t_grooved = stats["render_seconds"]
    t_plain = _best_render(plain, res, threads, repeats)["render_seconds"]
    ray_seconds, hits = min(_core.primary_ray_rate(plain.core, *res, threads=threads)
                            for _ in range(repeats))
    kernel_fps, with_grooves = _kernel_rate(grooved, res, threads)
    return {
        "stage": str(stage_path),
        "resolution": list(res),
        "threads": stats["threads"],
        "render_seconds_grooved": t_grooved,
        "render_seconds_plain": t_plain,
        "overhead_ratio": t_grooved / t_plain,
        "embree_primary_rays_per_second": res[0] * res[1] / ray_seconds,
        "kernel_footprints_per_second": kernel_fps,
        "kernel_footprints_with_grooves": with_grooves,
        "footprints_with_grooves_in_render": stats["counters"]["footprints_with_grooves"],
        "measured_at": time.strftime("%Y-%m-%d %H:%M:%S"),
    }


def add_overhead_parser(kinds):
    p = kinds.add_parser("overhead", help="grooved vs plain render time, kernel and ray rates",
                         description=__doc__,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", metavar="STAGE", help="USD stage with grooved surfaces")
    p.add_argument("--res", nargs=2, type=int, default=(1024, 1024), metavar=("W", "H"),
                   help="resolution (default 1024 1024)")
    p.add_argument("--threads", type=int, default=0, help="worker threads (default: all cores)")
    p.add_argument("--repeats", type=int, default=3,
                   help="renders per variant; the fastest counts (default 3)")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    p.set_defaults(func=_run_overhead)


def _run_overhead(args) -> int:
    r = overhead(args.stage, tuple(args.res), args.threads, max(1, args.repeats))
    print(f"{r['stage']} at {r['resolution'][0]}x{r['resolution'][1]}, 1 spp, "
          f"{r['threads']} threads:\n"
          f"  render_seconds grooved {r['render_seconds_grooved']:.4f}  plain "
          f"{r['render_seconds_plain']:.4f}  ratio {r['overhead_ratio']:.2f}x\n"
          f"  Embree primary rays (no shading) {r['embree_primary_rays_per_second'] / 1e6:.1f} M/s"
          f"\n  groove kernel {r['kernel_footprints_per_second'] / 1e6:.2f} M footprints/s")
    if args.json:
        publish_json(args.json, r)
    return 0
