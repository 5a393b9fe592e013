"""furrow bench section5-modes: what accuracy costs in time on section 5's
footprints (issue 9, item 5). STAGE is rendered at 1 spp twice, its
section-5 footprints (crossings, ends) measured by polygons (the default)
and by the paper's two segments (5.6: the footprint's axes, Jones-Perry
weighting; furrow:section5Footprint = segments), and each image is compared
with one geometry-method reference at --reference-spp (seed 1): the
relative RMSE over the pixels the reference covers, in the whole image, in
its lower half (near, for a floor seen from above its horizon such as
fig15's) and in its upper half (far), with the render seconds (the fastest
of 3 when under a second) and the footprints on each path.
"""
import time

from .contract import SECTION5_FOOTPRINTS
from .errors import FurrowError
from .outputs import publish_json


def _part_error(image, reference, rows):
    """bench.errors over a band of rows; None when the reference covers none."""
    from .bench import errors
    return errors(image[rows], reference[rows])[0] if (reference[rows, :, 3] > 0).any() else None


def modes_accuracy(stage_path, resolution=None, reference_spp=1024, threads=0,
                   camera=None) -> dict:
    from pxr import Usd

    from . import _core
    from .bench import _render, _translate
    from .delegate import SceneDelegate
    from .stage_io import open_stage
    stage = open_stage(stage_path)
    _, ref_scene, _ = _translate(stage, "geometry", camera, resolution)
    reference, ref_stats = _render(_core, ref_scene, reference_spp, 1, threads)
    del ref_scene
    h = reference.shape[0]
    parts = {"all": slice(0, h), "near": slice(h // 2, h), "far": slice(0, h // 2)}
    rows = []
    for mode in SECTION5_FOOTPRINTS:
        scene = SceneDelegate(stage, Usd.TimeCode.EarliestTime()).translate(
            camera, resolution, section5_footprint=mode)
        image, stats = _render(_core, scene, 1, 0, threads)
        c = stats["counters"]
        rows.append({"mode": mode, "render_seconds": stats["render_seconds"],
                     "section5_footprints": c["section5_footprints"],
                     "section5_segment_footprints": c["section5_segment_footprints"],
                     "footprints_shaded": c["footprints_shaded"],
                     **{f"rel_rmse_{k}": _part_error(image, reference, v)
                        for k, v in parts.items()}})
    return {"stage": str(stage_path), "resolution": list(reference.shape[1::-1]),
            "reference_spp": reference_spp, "reference_seconds": ref_stats["render_seconds"],
            "threads": ref_stats["threads"], "modes": rows,
            "measured_at": time.strftime("%Y-%m-%d %H:%M:%S")}


def add_section5_modes_parser(kinds):
    from .bench import add_view_options, add_view_parser
    p = add_view_parser(kinds, "section5-modes", "section 5 by polygons and by two segments: "
                        "error against the geometry method and render time", __doc__)
    p.add_argument("--reference-spp", type=int, default=1024, metavar="N",
                   help="samples per pixel of the geometry reference (default 1024)")
    add_view_options(p)
    p.set_defaults(func=_run_section5_modes)


def _run_section5_modes(args) -> int:
    if args.reference_spp < 1:
        raise FurrowError("--reference-spp must be at least 1")
    r = modes_accuracy(args.stage, tuple(args.res) if args.res else None, args.reference_spp,
                       args.threads, args.camera)
    w, h = r["resolution"]

    def pct(x):
        return "-" if x is None else f"{100 * x:.2f}%"
    print(f"furrow bench section5-modes: {r['stage']} at {w}x{h}, 1 spp, against the geometry "
          f"method at {r['reference_spp']} spp ({r['threads']} threads)")
    for m in r["modes"]:
        print(f"  {m['mode']:>8}: {m['render_seconds']:.3f} s, {m['section5_footprints']} of "
              f"{m['footprints_shaded']} footprints on the section-5 path; rel. RMSE "
              f"{pct(m['rel_rmse_all'])} (near {pct(m['rel_rmse_near'])}, far "
              f"{pct(m['rel_rmse_far'])})")
    if args.json:
        publish_json(args.json, r)
    return 0
