"""furrow bench farm: farm throughput against single-frame renders.

First every frame is rendered here, one after the other, with all cores
(`furrow render --frame F`): the sum of their render seconds is the work.
Then `furrow farm` renders the same frames on a LocalCluster (one
single-threaded worker per core, the default) and the farm's wall time,
from the first task submitted to the last result, is compared with that
sum. The overheads are reported beside it: cluster start-up, each task's
stage load (open, validate, translate), and what is left (Dask, writing):
the farm's own efficiency, the task render seconds per worker over the wall
time, which other jobs on a shared machine disturb less than the ratio.
--repeats alternates the two measurements, for machines whose load moves.
"""
import statistics
import dataclasses
import json
import os
import subprocess
import sys
import tempfile
import time

from .contract import EXR_COMPRESSIONS
from .errors import FurrowError


def add_farm_bench_parser(kinds):
    p = kinds.add_parser("farm", help="farm wall time vs the sum of single-frame renders",
                         description=__doc__.split("\n\n", 1)[1])
    p.add_argument("stage", metavar="STAGE", help="USD stage")
    p.add_argument("--frames", default="1-24", metavar="RANGE", help="frames (default 1-24)")
    p.add_argument("--res", nargs=2, type=int, default=(640, 360), metavar=("W", "H"),
                   help="resolution (default 640 360)")
    p.add_argument("--workers", type=int, default=0, metavar="N",
                   help="LocalCluster workers (default: one per core)")
    p.add_argument("--repeats", type=int, default=1, metavar="N",
                   help="alternate local and farm runs N times (default 1)")
    p.add_argument("--exr-compression", choices=EXR_COMPRESSIONS, default="zip", metavar="NAME",
                   help="both halves' EXR compression (default zip; rle writes ~4x faster, "
                   "files ~20%% larger)")
    p.add_argument("--farm-threads", type=int, default=None, metavar="N",
                   help="the farm's --threads per frame (default: furrow farm's, 1 on a "
                   "LocalCluster)")
    p.add_argument("--out", metavar="FILE.json", help="write the figures as JSON")
    p.set_defaults(func=_run_farm_bench)


def _measure(args, frames, tmp) -> dict:
    """One local sequence, then one farm run of the same frames."""
    from .render import RenderRequest, render
    base = RenderRequest(stage=args.stage, outputs=[os.path.join(tmp, "local.$F4.exr")],
                         resolution=tuple(args.res), exr_compression=args.exr_compression)
    local = [render(dataclasses.replace(base, frame=f)).stats for f in frames]
    summary = os.path.join(tmp, "summary.json")
    threads = [] if args.farm_threads is None else ["--threads", str(args.farm_threads)]
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "furrow.cli", "farm", args.stage, "-q",
                        "--frames", args.frames, "--res", *map(str, args.res),
                        "--workers", str(args.workers), "--summary", summary,
                        "--exr-compression", args.exr_compression, *threads,
                        "-o", os.path.join(tmp, "farm.$F4.exr")],
                       capture_output=True, text=True)
    command_seconds = time.perf_counter() - t0
    if r.returncode != 0:
        raise FurrowError(f"furrow farm failed: {r.stderr.strip()}")
    with open(summary) as f:
        farm = json.load(f)
    work = sum(s["render_seconds"] for s in local)
    return {
        "workers": farm["workers"],
        "local_render_seconds_sum": work,
        "local_load_seconds_sum": sum(s["load_seconds"] for s in local),
        "farm_wall_seconds": farm["wall_seconds"],
        "farm_cluster_startup_seconds": farm["cluster_seconds"],
        "farm_command_seconds": command_seconds,
        "farm_task_render_seconds_sum": farm["render_seconds_sum"],
        "farm_task_load_seconds_sum": farm["load_seconds_sum"],
        "ratio": farm["wall_seconds"] / work,
        "farm_efficiency": farm["render_seconds_sum"] / farm["workers"] / farm["wall_seconds"],
    }


def _run_farm_bench(args) -> int:
    from .frames import parse_frames
    if args.repeats < 1:
        raise FurrowError("--repeats must be at least 1")
    frames = parse_frames(args.frames)
    runs = []
    with tempfile.TemporaryDirectory(prefix="furrow-bench-farm-") as tmp:
        for _ in range(args.repeats):
            m = _measure(args, frames, tmp)
            runs.append(m)
            print(f"{len(frames)} frames at {args.res[0]}x{args.res[1]}: single-frame renders "
                  f"{m['local_render_seconds_sum']:.2f} s (sum of render seconds; loads "
                  f"{m['local_load_seconds_sum']:.2f} s more); farm on {m['workers']} workers "
                  f"{m['farm_wall_seconds']:.2f} s wall = {m['ratio']:.2f}x", flush=True)
            print(f"  farm overheads: cluster start-up {m['farm_cluster_startup_seconds']:.2f} s "
                  f"(not in the wall time), task loads {m['farm_task_load_seconds_sum']:.2f} s "
                  f"and renders {m['farm_task_render_seconds_sum']:.2f} s summed over workers "
                  f"(efficiency {m['farm_efficiency']:.0%}); whole command "
                  f"{m['farm_command_seconds']:.2f} s", flush=True)
    ratios = [m["ratio"] for m in runs]
    if len(runs) > 1:
        print(f"ratio median {statistics.median(ratios):.2f}x, best {min(ratios):.2f}x, "
              f"worst {max(ratios):.2f}x over {len(runs)} runs")
    if args.out:
        from .outputs import publish_json
        publish_json(args.out, {"stage": args.stage, "frames": len(frames),
                                "exr_compression": args.exr_compression,
                                "resolution": list(args.res), "runs": runs})
    return 0
