"""furrow render: stage in, image files and statistics out.

Pipeline: open the stage, translate it with the scene delegate (load
seconds), render in the C++ core (render seconds: from the start of the
BVH and groove data build to the finished image in memory), then write
every output atomically.
"""
import pathlib
import sys
import time
from dataclasses import dataclass, field
from typing import Optional

from pxr import Usd

from . import _core
from .delegate import SceneDelegate
from .errors import EXIT_UNREADABLE, FurrowError
from .stage_io import open_stage, write_json_atomic

IMAGE_EXTENSIONS = {".exr", ".png", ".jpg", ".jpeg", ".tif", ".tiff"}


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
    warnings: list = field(default_factory=list)  # one line each, for stderr


def _check_outputs(outputs):
    for out in outputs:
        p = pathlib.Path(out)
        if p.suffix.lower() not in IMAGE_EXTENSIONS:
            raise FurrowError(f"unsupported image format '{p.suffix}' (use .exr or .png)",
                              file=out)
        if not p.parent.is_dir() and str(p.parent) not in ("", "."):
            raise FurrowError("output folder does not exist", file=out,
                              exit_code=EXIT_UNREADABLE)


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


def render(req: RenderRequest) -> RenderOutcome:
    if req.method not in ("grooves", "geometry"):
        raise FurrowError(f"unknown method '{req.method}' (grooves or geometry)")
    if req.chordal_tolerance is not None and not req.chordal_tolerance > 0:
        raise FurrowError("--chordal-tolerance must be > 0 (UV units)")
    if req.spp < 1:
        raise FurrowError("--spp must be at least 1")
    if not 1 <= req.edge_spp <= 65536:
        raise FurrowError("--edge-spp must be between 1 and 65536")
    _check_outputs(req.outputs)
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
    image, core_stats = _core.render(scene.core, w, h, spp=req.spp, seed=req.seed,
                                     threads=req.threads, progress=req.progress,
                                     adaptive=req.adaptive, jitter=scene.jitter,
                                     edge_spp=req.edge_spp)
    if scene.camera.exposure_scale != 1.0:
        image[..., :3] *= scene.camera.exposure_scale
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
        "adaptive": req.adaptive,
        "edge_spp": req.edge_spp if req.spp == 1 and not req.adaptive else None,
        # Everything the stage holds that was not rendered (docs/conventions.md).
        "ignored": scene.ignored.as_stats(),
        "instances": scene.instances,
        "prototypes": scene.prototypes,
    }
    if req.method == "geometry":
        stats["geometry"] = {
            "triangles": sum(i["triangles"] for i in delegate.geometry_info),
            "wall_triangles": sum(i["wall_triangles"] for i in delegate.geometry_info),
            "chordal_tolerance": delegate.chordal_tolerance,
            "grooved_meshes": len(delegate.geometry_info),
        }
    for out in req.outputs:
        try:
            _core.write_image(out, image)
        except RuntimeError as e:
            raise FurrowError(str(e), file=out, exit_code=EXIT_UNREADABLE) from None
    if req.stats:
        write_json_atomic(req.stats, stats)
    warnings = list(scene.ignored.warnings)
    if scene.ignored.summary():
        warnings.append(scene.ignored.summary())
    return RenderOutcome(image, stats, warnings)
