"""furrow farm: the frames of a sequence as tasks on Dask distributed.

The client (this command) resolves every frame's outputs, skips the
complete ones with --resume, and submits one task per remaining frame to a
Dask scheduler: a LocalCluster of single-threaded worker processes on this
machine by default, any running scheduler with --scheduler (dask-jobqueue,
Kubernetes, `dask scheduler` + `dask worker` by hand). A task renders its
frame from the stage path exactly as `furrow render --frame F` does (renders
are deterministic), writes its outputs atomically and returns its timings.
Dask reschedules the tasks of a worker that dies; a task that raises is
retried (--retries); invalid data (a FurrowError) is not retried, since it
fails the same way everywhere.
"""
import argparse
import dataclasses
import logging
import os
import pathlib
import re
import socket
import statistics
import sys
import time
import uuid

import numpy as np

from .errors import EXIT_INVALID, FurrowError

_HELP = """\
Render frames of a stage as tasks on a Dask cluster.

Takes the options of `furrow render` (outputs from -o with frame tokens, or
from the stage's RenderProducts). Every worker must see the stage and the
output folders at the same paths (a shared file system) and have furrow
installed. Outputs are written atomically; --resume skips frames whose
outputs exist and are complete (readable to the last pixel, with the
expected size, channels and frame). --threads is per frame: default 1 on the
LocalCluster (one worker process per core), all the worker machine's cores
with --scheduler (start those workers with --nthreads 1)."""


def add_farm_parser(sub):
    from .cli import EXIT_CODES, add_frame_options, add_verbosity_options
    p = sub.add_parser("farm", help="render a frame range on Dask distributed",
                       description=_HELP, epilog=EXIT_CODES,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", metavar="STAGE", help="USD stage to render")
    p.add_argument("-o", "--output", action="append", metavar="OUT",
                   help="output image with a frame token ($F4, ####); default: the render "
                   "settings' RenderProducts")
    add_frame_options(p)
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (tcp://host:8786); default: a LocalCluster "
                   "on this machine")
    p.add_argument("--workers", type=int, default=0, metavar="N",
                   help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--buckets", type=int, default=1, metavar="N",
                   help="split every frame into N bands of rows, each its own task; the "
                   "client stitches them into files identical to a whole-frame render "
                   "(for single huge frames; default 1)")
    p.add_argument("--resume", action="store_true",
                   help="skip frames whose outputs exist and are complete")
    p.add_argument("--retries", type=int, default=2, metavar="N",
                   help="re-run a failed task up to N times (default 2)")
    p.add_argument("--summary", metavar="FILE.json",
                   help="write per-frame timings, workers and the frames skipped as JSON")
    add_verbosity_options(p)
    p.set_defaults(func=run_farm)


def render_task(request: dict) -> dict:
    """One frame on a worker. Invalid data comes back as a result, not an
    exception, so that Dask does not retry what cannot succeed."""
    from .render import RenderRequest, render
    started = time.time()
    try:
        stats = render(RenderRequest(**request)).stats
    except FurrowError as e:
        return {"frame": request["frame"], "error": str(e), "exit_code": e.exit_code}
    result = {"frame": request["frame"], "render_seconds": stats["render_seconds"],
              "load_seconds": stats["load_seconds"], "task_seconds": time.time() - started,
              "outputs": [o for p in stats["products"] for o in p["outputs"]],
              "worker": f"{socket.gethostname()}:{os.getpid()}"}
    if request["bucket"]:
        result.update(bucket=request["bucket"][0], products=stats["products"])
    return result


def write_stitched(buckets: list) -> dict:
    """Write one frame from all its bucket results (in bucket order): each
    product's bands stacked into the rows they came from. Returns the
    frame's result, timings summed over the buckets."""
    from .render import write_output
    for k, first in enumerate(buckets[0]["products"]):
        bands = [b["products"][k] for b in buckets]
        pixels = np.concatenate([band["pixels"] for band in bands], axis=0)
        rect = (first["rect"][0], bands[0]["rect"][1], first["rect"][2], bands[-1]["rect"][3])
        meta = dict(first["metadata"], **{"furrow:buckets": len(buckets)})
        for key in ("furrow:renderSeconds", "furrow:loadSeconds"):
            meta[key] = float(sum(band["metadata"][key] for band in bands))
        for path in first["outputs"]:
            write_output(path, first, pixels, rect, first["display"], meta)
    return {"frame": buckets[0]["frame"], "outputs": buckets[0]["outputs"],
            "render_seconds": sum(b["render_seconds"] for b in buckets),
            "load_seconds": sum(b["load_seconds"] for b in buckets),
            "task_seconds": sum(b["task_seconds"] for b in buckets),
            "worker": ",".join(sorted({b["worker"] for b in buckets}))}


def warm_up() -> str:
    """Run on every worker before the first frame: importing pxr and the
    core takes seconds, a start-up cost rather than a frame's. So do the
    validators' registration with UsdValidation and numpy.ma, which
    np.unique imports on its first call (~0.1 s in the first frame's load,
    measured)."""
    import numpy.ma  # noqa: F401
    from . import render  # noqa: F401
    from .validation.registry import register_validators
    register_validators()
    return socket.gethostname()


def output_complete(planned: dict, frame) -> bool:
    """Whether an output exists and is whole: every pixel reads back, with
    the planned size (and for EXR the channels and the frame it is of)."""
    from . import _core
    if not os.path.isfile(planned["path"]):
        return False
    try:
        image = _core.read_image(planned["path"])
    except (RuntimeError, ValueError):
        return False
    h, w = image["pixels"].shape[:2]
    if (w, h) != tuple(planned["size"]):
        return False
    if not planned["path"].lower().endswith(".exr"):
        return True
    attrs = image["attributes"]
    return image["channels"] == planned["channels"] and (
        frame is None or attrs.get("furrow:frame") == float(frame))


# furrow.outputs' temporaries: .NAME.PID-RANDOM.tmpEXT beside NAME.EXT.
_TEMPORARY = re.compile(r"\.\d+-[0-9a-f]{8}\.tmp")


def remove_stale_temporaries(paths):
    """Temporaries of killed tasks (furrow.outputs) once the farm is over:
    nothing writes them any more."""
    for path in map(pathlib.Path, paths):
        for tmp in path.parent.glob(f".{path.stem}.*.tmp{path.suffix}"):
            if _TEMPORARY.fullmatch(tmp.name[1 + len(path.stem):-len(path.suffix) or None]):
                tmp.unlink(missing_ok=True)


class _ProgressReport:
    """Frames done and the ETA: a bar on a terminal, ALF_PROGRESS lines
    (which farm log parsers read) otherwise; nothing with -q."""

    def __init__(self, total, quiet, unit):
        self.total, self.done, self.t0, self.unit = total, 0, time.perf_counter(), unit
        self.tty, self.quiet = sys.stderr.isatty(), quiet

    def tick(self):
        self.done += 1
        if self.quiet or not self.total:
            return
        pct = 100 * self.done // self.total
        if not self.tty:
            print(f"ALF_PROGRESS {pct}%", file=sys.stderr, flush=True)
            return
        elapsed = time.perf_counter() - self.t0
        eta = elapsed / self.done * (self.total - self.done)
        bar = "#" * (pct * 30 // 100)
        print(f"\rfarm [{bar:<30}] {self.done}/{self.total} {self.unit}, ETA {eta:.0f} s",
              end="\n" if self.done == self.total else "", file=sys.stderr, flush=True)


def _client(args, log):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise FurrowError("furrow farm needs Dask: pip install 'dask[distributed]'") from None
    if args.scheduler:
        try:
            return Client(args.scheduler, timeout="20s"), None
        except (OSError, TimeoutError) as e:
            raise FurrowError(f"cannot reach the Dask scheduler {args.scheduler} ({e})") from None
    import dask
    workers = args.workers or os.cpu_count() or 1
    # One single-threaded process per worker: a frame's TBB threads are set
    # by --threads, and processes keep USD's and TBB's globals apart. Dask's
    # statistical profiler (a stack sample every 10 ms) and its GIL monitor
    # (every 1 ms) see nothing of a render in C++ and take the GIL from the
    # frame's Python parts: off on the workers we start (the Nanny hands them
    # this config). Logs below CRITICAL stay quiet: a worker's heartbeat
    # meeting the closing scheduler at the end is not an error of the farm,
    # whose own failures are reported from the tasks' results.
    with dask.config.set({"distributed.worker.profile.enabled": False,
                          "distributed.admin.system-monitor.gil.enabled": False}):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.CRITICAL)
    log(f"LocalCluster of {workers} workers")
    return Client(cluster), cluster


def _dashboard(client) -> str:
    services = client.scheduler_info().get("services", {})
    if "dashboard" not in services:
        return "no dashboard (install bokeh for Dask's)"
    return f"dashboard {client.dashboard_link}"


def run_farm(args) -> int:
    from .cli import frames_of, plan_sequence, request_from_args
    log = (lambda *a: None) if args.quiet else (
        lambda msg: print(f"furrow farm: {msg}", file=sys.stderr, flush=True))
    if args.retries < 0:
        raise FurrowError("--retries must be >= 0")
    if args.workers < 0:
        raise FurrowError("--workers must be >= 0")
    if not 1 <= args.buckets <= 65536:
        raise FurrowError("--buckets must be between 1 and 65536")
    base = request_from_args(args)
    # Paths as this machine sees them: workers run elsewhere, in other folders.
    base = dataclasses.replace(
        base, stage=os.path.abspath(base.stage), progress=False, alf_progress=False,
        outputs=[os.path.abspath(o) for o in base.outputs], base_dir=os.getcwd(),
        stats=os.path.abspath(base.stats) if base.stats else None,
        threads=base.threads or (1 if not args.scheduler else 0))
    frames = frames_of(args)
    plans = plan_sequence(base, frames)
    all_paths = [p["path"] for ps in plans.values() for p in ps]
    skipped = [f for f in frames
               if args.resume and all(output_complete(p, f) for p in plans[f])]
    todo = [f for f in frames if f not in skipped]
    if skipped:
        log(f"--resume: {len(skipped)} of {len(frames)} frames complete, skipped")
    results, timing = _run_tasks(args, base, todo, log) if todo else ([], {})
    remove_stale_temporaries(all_paths)
    failed = [r for r in results if "error" in r]
    done = sorted((r for r in results if "error" not in r), key=lambda r: r["frame"])
    _report(args, log, frames, skipped, done, failed, timing)
    if failed:
        first = failed[0]
        lost = len({r["frame"] for r in failed})  # a frame fails once per failed bucket
        raise FurrowError(f"{lost} of {len(todo)} frames failed; frame "
                          f"{first['frame']:g}: {first['error']}",
                          exit_code=first.get("exit_code", EXIT_INVALID))
    return 0


def _run_tasks(args, base, todo, log):
    """(results, timing): timing has the cluster start-up seconds (connect,
    warm the workers up), the number of machines, and the wall seconds from
    the first submit to the last result."""
    from dask.distributed import as_completed
    t0 = time.perf_counter()
    client, cluster = _client(args, log)
    try:
        if not client.scheduler_info().get("workers"):
            log("waiting for a worker to join the scheduler")
            client.wait_for_workers(1)
        hosts = set(client.run(warm_up).values())
        timing = {"cluster_seconds": time.perf_counter() - t0, "hosts": len(hosts)}
        t1 = time.perf_counter()
        workers = len(client.scheduler_info().get("workers", {}))
        log(f"scheduler {client.scheduler.address}, {workers} workers on {len(hosts)} "
            f"machine(s), {_dashboard(client)}")
        run = uuid.uuid4().hex[:8]  # task keys readable on the dashboard, unique per run
        n = args.buckets
        tasks = [(f, b) for f in todo for b in range(n)]
        futures = [client.submit(render_task, dataclasses.asdict(dataclasses.replace(
                       base, frame=f, bucket=(b, n) if n > 1 else None)),
                       key=f"furrow-frame-{f:g}-{b}-{run}", retries=args.retries)
                   for f, b in tasks]
        task_of = {future.key: task for future, task in zip(futures, tasks)}
        progress = _ProgressReport(len(tasks), args.quiet, "frames" if n == 1 else "buckets")
        results, pending = [], {}
        for future in as_completed(futures):
            frame, bucket = task_of[future.key]
            try:
                result = future.result()
            except Exception as e:  # a task out of retries, or its worker died too often
                result = {"frame": frame, "error": f"{type(e).__name__}: {e}".strip()}
            progress.tick()
            if n == 1 or "error" in result:  # a failed bucket fails its frame
                results.append(result)
                continue
            pending.setdefault(frame, {})[bucket] = result
            if len(pending[frame]) == n:  # every band is in: write the frame
                bands = pending.pop(frame)
                results.append(write_stitched([bands[b] for b in range(n)]))
        timing.update(wall_seconds=time.perf_counter() - t1, workers=workers)
        return results, timing
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _report(args, log, frames, skipped, done, failed, timing):
    seconds = [r["render_seconds"] for r in done]
    wall = timing.get("wall_seconds", 0.0)
    if args.verbose:
        for r in done:
            log(f"frame {r['frame']:g}: {', '.join(r['outputs'])} on {r['worker']}, load "
                f"{r['load_seconds']:.3f} s, render {r['render_seconds']:.3f} s")
    if seconds:
        log(f"{len(done)} frames rendered, {len(skipped)} skipped, {len(failed)} failed in "
            f"{wall:.2f} s wall; render seconds per frame min {min(seconds):.3f} median "
            f"{statistics.median(seconds):.3f} max {max(seconds):.3f}, sum {sum(seconds):.2f}")
    elif not failed:
        log(f"nothing to render: all {len(frames)} frames complete")
    if args.summary:
        from .outputs import publish_json
        publish_json(args.summary, {
            "frames": frames, "skipped": skipped, "rendered": done, "failed": failed,
            "render_seconds_sum": sum(seconds),
            "load_seconds_sum": sum(r["load_seconds"] for r in done), **timing})
