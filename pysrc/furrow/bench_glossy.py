"""furrow bench glossy: what glossy and diffuse inter-reflection (section
6.3, groove:glossyDirections) costs and changes (issue 10, item 4). STAGE
is rendered by the grooves method at 1 spp (seed 0) with N directions per
glossy facet portion or hit, for each N of --directions; for each, the
render seconds (the fastest of 3 when under a second), the directions
sampled and scene rays traced, the image's mean, and how it differs from
the image without the effect (N = 0): the mean of the pixel difference
(the light the effect adds) and the mean absolute difference, both
relative to the mean of the N = 0 image, over the pixels the image covers.
"""
import time

import numpy as np

from .contract import MAX_GLOSSY_DIRECTIONS
from .errors import FurrowError
from .outputs import publish_json

DIRECTIONS = (0, 1, 4, 16)


def glossy_cost(stage_path, directions=DIRECTIONS, resolution=None, threads=0,
                camera=None) -> dict:
    from pxr import Usd

    from . import _core
    from .bench import _render
    from .delegate import SceneDelegate
    from .stage_io import open_stage
    stage = open_stage(stage_path)
    rows, base = [], None
    for n in (0, *[d for d in directions if d != 0]):
        delegate = SceneDelegate(stage, Usd.TimeCode.EarliestTime())
        delegate.settings.grooves.glossy_directions = n
        scene = delegate.translate(camera, resolution)
        image, stats = _render(_core, scene, 1, 0, threads)
        rgb = image[..., :3].astype(np.float64)
        covered = image[..., 3] > 0
        if base is None:
            base = rgb
        mean0 = float(base[covered].mean()) if covered.any() else 0.0
        diff = (rgb - base)[covered]
        c = stats["counters"]
        rows.append({"directions": n, "render_seconds": stats["render_seconds"],
                     "glossy_directions_sampled": c["glossy_directions"],
                     "scene_rays": c["scene_rays"],
                     "enabled": stats["effects"]["glossy_indirect"]["enabled"],
                     "mean": float(rgb[covered].mean()) if covered.any() else 0.0,
                     "mean_change": float(diff.mean()) / mean0 if mean0 > 0 else None,
                     "mean_abs_change": float(np.abs(diff).mean()) / mean0 if mean0 > 0
                     else None})
    reason = stats["effects"]["glossy_indirect"]["reason"]
    return {"stage": str(stage_path), "resolution": list(base.shape[1::-1]), "rows": rows,
            "threads": stats["threads"], "reason": reason,
            "measured_at": time.strftime("%Y-%m-%d %H:%M:%S")}


def add_glossy_parser(kinds):
    from .bench import add_view_options, add_view_parser
    p = add_view_parser(kinds, "glossy", "what glossy inter-reflection (section 6.3) costs and "
                        "changes: render time and image change for N directions", __doc__)
    p.add_argument("--directions", nargs="+", type=int, default=list(DIRECTIONS), metavar="N",
                   help=f"groove:glossyDirections values, 0 to {MAX_GLOSSY_DIRECTIONS} "
                   "(default 0 1 4 16; 0 is always rendered, as the baseline)")
    add_view_options(p)
    p.set_defaults(func=_run_glossy)


def _run_glossy(args) -> int:
    bad = [n for n in args.directions if not 0 <= n <= MAX_GLOSSY_DIRECTIONS]
    if bad:
        raise FurrowError(f"--directions: {bad[0]} is outside [0, {MAX_GLOSSY_DIRECTIONS}]")
    r = glossy_cost(args.stage, args.directions, tuple(args.res) if args.res else None,
                    args.threads, args.camera)
    w, h = r["resolution"]
    base = r["rows"][0]["render_seconds"]
    print(f"furrow bench glossy: {r['stage']} at {w}x{h}, grooves method, 1 spp "
          f"({r['threads']} threads); {r['reason']}")
    for row in r["rows"]:
        change = "" if row["directions"] == 0 else (
            f"; adds {100 * row['mean_change']:.2f}% of the mean (mean |change| "
            f"{100 * row['mean_abs_change']:.2f}%)")
        print(f"  N = {row['directions']:>3}: {row['render_seconds']:.3f} s "
              f"(x{row['render_seconds'] / base:.2f}), {row['glossy_directions_sampled']} "
              f"directions, {row['scene_rays']} scene rays, mean {row['mean']:.4f}{change}")
    if args.json:
        publish_json(args.json, r)
    return 0
