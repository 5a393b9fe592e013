"""furrow render: stage in, image files and statistics out.

Pipeline: check the request and every output (outputs.OutputSet: extension,
folder, permission) before the stage is opened, open the stage, translate
it with the scene delegate (load seconds; every big allocation is first
counted in the delegate's MemoryBudget), render in the C++ core (render
seconds: from the start of the BVH and groove data build to the finished
image in memory) in a worker thread that SIGINT/SIGTERM cancel, write every
output to its hidden temporary and publish them together.
"""
import math
import time
from dataclasses import dataclass, field
from typing import Optional

from pxr import Usd

from . import _core, contract
from .delegate import SceneDelegate
from .errors import EXIT_UNREADABLE, FurrowError
from .interrupts import run_interruptible
from .outputs import IMAGE_EXTENSIONS, OutputSet, write_json
from .stage_io import open_stage


@dataclass
class RenderRequest:
    stage: str
    outputs: list
    camera: Optional[str] = None
    resolution: Optional[tuple] = None
    spp: int = 1
    frame: Optional[float] = None
    threads: int = 0
    seed: int = 0
    method: str = "grooves"
    stats: Optional[str] = None
    progress: bool = False
    effects: dict = field(default_factory=dict)  # effect name -> on/off override
    adaptive: bool = False  # refine pixels whose first samples differ, up to spp
    chordal_tolerance: Optional[float] = None  # geometry method; None = render settings'
    edge_spp: int = 16  # at spp 1: strata for pixels on coverage edges (1 = off)


@dataclass
class RenderOutcome:
    image: object
    stats: dict = field(default_factory=dict)


def _refuse_invalid(stage, label):
    """Groove data that `furrow validate` rejects is refused here too, with
    the same rule and fix, before any work is done."""
    from .validation import validate_stage
    errors = [i for i in validate_stage(stage, label) if i.severity == "error"]
    if errors:
        first = errors[0]
        more = f" (and {len(errors) - 1} more; run furrow validate)" if len(errors) > 1 else ""
        raise FurrowError(f"[{first.rule}] {first.message} (fix: {first.fix}){more}",
                          file=first.file, prim=first.prim, prop=first.property)


def _check_request(req: RenderRequest) -> None:
    """The library's side of the input contract (the command line's types
    check the same ranges while parsing)."""
    if req.method not in ("grooves", "geometry"):
        raise FurrowError(f"unknown method '{req.method}' (grooves or geometry)")
    if req.chordal_tolerance is not None:
        contract.check("--chordal-tolerance", req.chordal_tolerance,
                       contract.MIN_CHORDAL_TOLERANCE, math.inf)
    contract.check("--spp", req.spp, 1, contract.MAX_SPP)
    contract.check("--edge-spp", req.edge_spp, 1, contract.MAX_SPP)
    contract.check("--threads", req.threads, 0, contract.MAX_THREADS)
    contract.check("--seed", req.seed, 0, contract.MAX_SEED)
    if req.frame is not None:
        contract.check("--frame", float(req.frame), -math.inf, math.inf)


def render(req: RenderRequest) -> RenderOutcome:
    _check_request(req)
    files = {out: IMAGE_EXTENSIONS for out in req.outputs}
    if req.stats:
        files[req.stats] = {".json"}
    with OutputSet(files) as outputs:  # before any work: a bad output fails at once
        t0 = time.perf_counter()
        stage = open_stage(req.stage)
        tc = Usd.TimeCode(req.frame) if req.frame is not None else Usd.TimeCode.EarliestTime()
        try:
            _refuse_invalid(stage, req.stage)
            delegate = SceneDelegate(stage, tc, method=req.method)
            if req.chordal_tolerance is not None:  # the command line over the render settings
                delegate.settings.grooves.chordal_tolerance = req.chordal_tolerance
            scene = delegate.translate(req.camera, req.resolution, req.effects)
        except FurrowError as e:
            e.file = e.file or req.stage
            raise
        load_seconds = time.perf_counter() - t0
        w, h = scene.resolution
        image, core_stats = run_interruptible(
            _core.render, scene.core, w, h, spp=req.spp, seed=req.seed, threads=req.threads,
            progress=req.progress, adaptive=req.adaptive, jitter=scene.jitter,
            edge_spp=req.edge_spp)
        stats = _stats(req, scene, delegate, core_stats, load_seconds)
        for out in req.outputs:
            try:
                _core.write_image(outputs.temporary(out), image)
            except RuntimeError as e:  # OpenImageIO's message names the temporary
                raise FurrowError(f"cannot be written ({_tail(e)})", file=out,
                                  exit_code=EXIT_UNREADABLE) from None
        if req.stats:
            try:
                write_json(outputs.temporary(req.stats), stats)
            except OSError as e:
                raise FurrowError(f"cannot be written ({e.strerror})", file=req.stats,
                                  exit_code=EXIT_UNREADABLE) from None
        outputs.publish()
    return RenderOutcome(image, stats)


def _tail(err: Exception) -> str:
    """OpenImageIO's reason without the temporary's path in front of it."""
    return " ".join(str(err).split(": ", 1)[-1].split())


def _stats(req, scene, delegate, core_stats, load_seconds) -> dict:
    w, h = scene.resolution
    stats = {
        "render_seconds": core_stats["render_seconds"],
        "load_seconds": load_seconds,
        "threads": core_stats["threads"],
        "spp": req.spp,
        "resolution": [w, h],
        "method": req.method,
        "camera": scene.camera_path,
        "effects": core_stats["effects"],
        "counters": core_stats["counters"],
        "memory_bytes": core_stats["memory_bytes"],
        "memory_estimate_bytes": delegate.budget.total,
        "adaptive": req.adaptive,
        "edge_spp": req.edge_spp if req.spp == 1 and not req.adaptive else None,
        "warnings": scene.warnings,
    }
    if req.method == "geometry":
        stats["geometry"] = {
            "triangles": sum(i["triangles"] for i in delegate.geometry_info),
            "wall_triangles": sum(i["wall_triangles"] for i in delegate.geometry_info),
            "chordal_tolerance": delegate.chordal_tolerance,
            "grooved_meshes": len(delegate.geometry_info),
        }
    return stats
