"""furrow render: stage in, image files and statistics out.

Pipeline: check the request and every output (outputs.OutputSet: extension,
folder, permission) before the work, open the stage, translate it with the
scene delegate (load seconds; every big allocation is first counted in the
delegate's MemoryBudget), render in the C++ core (render seconds: from the
start of the BVH and groove data build to the finished image in memory) in
a worker thread that SIGINT/SIGTERM cancel, write every output to its
hidden temporary and publish them together. The outputs are the command
line's -o files, else the RenderProducts of the render settings
(furrow.render_products), each rendered with its own camera framing from
the one translated scene.
"""
import collections
import contextlib
import json
import math
import os
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from pxr import Usd, UsdGeom, UsdRender

from . import __version__, _core, contract
from .delegate import SceneDelegate
from .errors import EXIT_UNREADABLE, FurrowError
from .frames import expand_frame_tokens, has_frame_token
from .interrupts import run_interruptible
from .outputs import IMAGE_EXTENSIONS, OutputSet, write_json
from .render_products import (ProductSpec, assemble_channels, beauty_vars, camera_metadata,
                              data_window_pixels, motion_blur_allowed, read_products)
from .stage_index import StageIndex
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
    # (name, width in pixels) of the pixel filter; None = the render settings'
    pixel_filter: Optional[tuple] = None
    settings: Optional[str] = None  # RenderSettings prim (default: the stage's)
    alf_progress: bool = False  # "ALF_PROGRESS n%" lines (farm log parsers) instead of a bar
    # Write the render settings' RenderProducts (the CLI without -o); else
    # the beauty goes to `outputs`, which may be empty (an in-memory render).
    products: bool = False
    base_dir: Optional[str] = None  # relative productNames resolve here (default: cwd)
    # (index, count): render band `index` of `count` of every product's
    # pixels and return them in stats["products"] instead of writing files.
    bucket: Optional[tuple] = None
    # Shutter samples: the beauty is the mean of renders at this many times
    # spread over the camera's [shutter:open, shutter:close] (1 = the instant).
    motion_samples: int = 1
    # Every EXR's compression (one of contract.EXR_COMPRESSIONS); None: each
    # product's driver:parameters:OpenEXR:compression, else zip.
    exr_compression: Optional[str] = None
    # How section-5 footprints are measured (contract.SECTION5_FOOTPRINTS);
    # None: the render settings' furrow:section5Footprint, else polygon.
    section5_footprint: Optional[str] = None
    # groove:glossyDirections over the render settings' (None: keep theirs).
    glossy_directions: Optional[int] = None


@dataclass
class RenderOutcome:
    image: object
    stats: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)  # one line each, for stderr


def _check_frame_tokens(outputs):
    for out in outputs:
        if has_frame_token(out):
            raise FurrowError("has a frame token ($F4, ####) left after expansion", file=out)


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
    contract.check("--motion-samples", req.motion_samples, 1, 1024)
    if req.frame is not None:
        contract.check("--frame", float(req.frame), -math.inf, math.inf)
    if req.motion_samples > 1 and req.frame is None:
        raise FurrowError("--motion-samples needs --frame or --frames (the shutter opens "
                          "relative to a frame)")
    if req.exr_compression is not None and req.exr_compression not in contract.EXR_COMPRESSIONS:
        raise FurrowError(f"--exr-compression '{req.exr_compression}' is unknown "
                          f"({', '.join(contract.EXR_COMPRESSIONS)})")
    if req.glossy_directions is not None:
        contract.check("--glossy-directions", req.glossy_directions, 0,
                       contract.MAX_GLOSSY_DIRECTIONS)
    if req.section5_footprint is not None and \
            req.section5_footprint not in contract.SECTION5_FOOTPRINTS:
        raise FurrowError(f"--section5-footprint '{req.section5_footprint}' is unknown "
                          f"({', '.join(contract.SECTION5_FOOTPRINTS)})")
    if req.products and req.outputs:
        raise FurrowError("-o replaces the RenderProducts: give one or the other")


# The errors of the stages validated in this process, by _layers_key: a
# sequence, or a farm worker, renders many frames of the same files, and the
# rules do not depend on the frame (they read every time sample), so an
# unchanged set of layers is validated once (~10 ms of a fig14 frame's ~0.4 s
# on one thread). A few entries: a worker may alternate between stages.
_VALIDATED: "collections.OrderedDict" = collections.OrderedDict()
_VALIDATED_ENTRIES = 8


def _layers_key(stage, label):
    """Every layer the stage composes, by identifier and its file's inode,
    size and modification time (an edited or replaced layer is another key),
    or None when a layer has no file or unsaved edits (the session layer
    empty is fine)."""
    layers = []
    for layer in stage.GetUsedLayers():
        if layer.anonymous and layer.empty:
            continue
        if layer.anonymous or layer.dirty or not layer.realPath:
            return None
        try:
            st = os.stat(layer.realPath)
        except OSError:
            return None
        layers.append((layer.identifier, st.st_ino, st.st_size, st.st_mtime_ns))
    return (label, *sorted(layers))


def _refuse_invalid(stage, label, index):
    """Groove data that `furrow validate` rejects is refused here too, with
    the same rule and fix, before any work is done."""
    from .validation import validate_stage
    key = _layers_key(stage, label)
    errors = _VALIDATED.get(key) if key is not None else None
    if errors is None:
        errors = [i for i in validate_stage(stage, label, index) if i.severity == "error"]
        if key is not None:
            _VALIDATED[key] = errors
            while len(_VALIDATED) > _VALIDATED_ENTRIES:
                _VALIDATED.popitem(last=False)
    else:
        _VALIDATED.move_to_end(key)
    if errors:
        first = errors[0]
        more = f" (and {len(errors) - 1} more; run furrow validate)" if len(errors) > 1 else ""
        raise FurrowError(f"[{first.rule}] {first.message} (fix: {first.fix}){more}",
                          file=first.file, prim=first.prim, prop=first.property)


def _products(req: RenderRequest, stage, settings) -> list:
    """(ProductSpec, output paths) of this frame: the RenderProducts of
    `settings` (RenderSettingsData; --camera and --res still override
    theirs) when req.products, else the -o files as one RGBA product."""
    frame = req.frame
    expand = (lambda n: n) if frame is None else (lambda n: expand_frame_tokens(n, frame))
    if not req.products:
        spec = ProductSpec(name="", camera=req.camera, resolution=req.resolution,
                           vars=beauty_vars(), motion_blur=not settings.prim or
                           motion_blur_allowed((UsdRender.Settings(settings.prim),)))
        planned = [(spec, [expand(o) for o in req.outputs])]
    else:
        products = read_products(stage, UsdRender.Settings(settings.prim)) \
            if settings.prim else []
        if not products:
            raise FurrowError("no outputs: pass -o OUT.exr, or give the render settings "
                              "RenderProducts")
        planned = [(spec, [os.path.join(req.base_dir or "", expand(spec.name))])
                   for spec in products]
    for spec, _ in planned:  # the command line over the products' own
        spec.camera = req.camera or spec.camera
        spec.compression = req.exr_compression or spec.compression
        spec.resolution = tuple(req.resolution) if req.resolution else spec.resolution
    return planned


def _metadata(req, stage_path, spec, cam, cam_path, mesh_paths, seconds) -> dict:
    """Render metadata for the EXR header (furrow:* and OpenEXR's camera)."""
    meta = {
        "software": f"furrow {__version__}",
        "furrow:version": __version__,
        "furrow:stage": stage_path,
        # the framing camera when the stage has none (issue 11's default)
        "furrow:camera": cam_path or "(framing camera)",
        "furrow:method": req.method,
        "furrow:spp": req.spp,
        "furrow:seed": req.seed,
        "furrow:renderSeconds": float(seconds["render"]),
        "furrow:loadSeconds": float(seconds["load"]),
        "PixelAspectRatio": float(spec.pixel_aspect),
    }
    if req.frame is not None:
        meta["furrow:frame"] = float(req.frame)
    if spec.prim:
        meta["furrow:product"] = spec.prim
    if any(v.source == "primId" for v in spec.vars):
        meta["furrow:primIds"] = json.dumps(mesh_paths)  # primId n is mesh_paths[n]
    meta.update(camera_metadata(cam))
    return meta


def write_output(path, layout, pixels, rect, res, meta, outputs=None):
    """One output file of a product: pixels (H, W, C) of `rect` inside the
    res-sized image, into `outputs`' temporary for it (published with the
    others), or on its own, atomically, when outputs is None (the farm).
    layout: {channels, half_channels, compression} of the EXR."""
    with contextlib.ExitStack() as stack:
        if outputs is None:
            outputs = stack.enter_context(OutputSet({path: IMAGE_EXTENSIONS}))
            own = True
        else:
            own = False
        tmp = outputs.temporary(path)
        try:
            if path.lower().endswith(".exr"):
                _core.write_exr(tmp, pixels, layout["channels"], origin=(rect[0], rect[1]),
                                display=tuple(res), attributes=meta,
                                compression=layout["compression"],
                                half_channels=layout["half_channels"])
            else:  # an 8-bit preview of the beauty (-o OUT.png: channels R G B A)
                _core.write_image(tmp, pixels)
        except RuntimeError as e:  # OpenImageIO's message names the temporary
            raise FurrowError(f"cannot be written ({_tail(e)})", file=path,
                              exit_code=EXIT_UNREADABLE) from None
        if own:
            outputs.publish()


def _tail(err: Exception) -> str:
    """OpenImageIO's reason without the temporary's path in front of it."""
    return " ".join(str(err).split(": ", 1)[-1].split())


def planned_outputs(req: RenderRequest, stage) -> list:
    """What render(req) will write, without rendering: one dict per file
    with its path, channels (EXR) and pixel size, for sequence checks and
    the farm's --resume. Resolution as the delegate resolves it."""
    from .delegate.render_settings_adapter import find_render_settings
    from .delegate.scene_delegate import DEFAULT_RESOLUTION
    settings = find_render_settings(stage, req.settings)
    planned = []
    for spec, paths in _products(req, stage, settings):
        res = spec.resolution or settings.resolution or DEFAULT_RESOLUTION
        x0, y0, x1, y1 = data_window_pixels(spec.data_window, *res)
        planned += [{"path": p, "channels": spec.channels, "size": (x1 - x0, y1 - y0)}
                    for p in paths]
    return planned


def render(req: RenderRequest) -> RenderOutcome:
    """Render one frame of every output (the -o files or the products)."""
    _check_request(req)
    stats_path = None
    if req.stats:
        stats_path = expand_frame_tokens(req.stats, req.frame) if req.frame is not None \
            else req.stats
    files = {}
    if req.outputs:  # checked before the stage is even opened
        outs = req.outputs if req.frame is None else \
            [expand_frame_tokens(o, req.frame) for o in req.outputs]
        _check_frame_tokens(outs)
        files = {o: IMAGE_EXTENSIONS for o in outs}
    with contextlib.ExitStack() as stack:
        outputs = None
        if not req.products and not req.bucket:
            outputs = stack.enter_context(OutputSet(
                {**files, **({stats_path: {".json"}} if stats_path else {})}))
        t0 = time.perf_counter()
        stage = open_stage(req.stage)
        tc = Usd.TimeCode(req.frame) if req.frame is not None else Usd.TimeCode.EarliestTime()
        try:
            index = StageIndex(stage)  # one traversal for validation and the delegate
            _refuse_invalid(stage, req.stage, index)
            delegate = SceneDelegate(stage, tc, method=req.method, settings_path=req.settings,
                                     index=index)
            if req.chordal_tolerance is not None:  # the command line over the render settings
                delegate.settings.grooves.chordal_tolerance = req.chordal_tolerance
            if req.glossy_directions is not None:
                delegate.settings.grooves.glossy_directions = req.glossy_directions
            products = _products(req, stage, delegate.settings)
            if outputs is None and not req.bucket:  # the products' files, before the work
                paths = [p for _, ps in products for p in ps]
                _check_frame_tokens(paths)
                outputs = stack.enter_context(OutputSet(
                    {**{p: {".exr"} for p in paths},
                     **({stats_path: {".json"}} if stats_path else {})}))
            first = products[0][0]
            scene = delegate.translate(first.camera, first.resolution, req.effects,
                                       section5_footprint=req.section5_footprint)
            if req.method == "geometry" and any(v.source.startswith("groove:")
                                                for spec, _ in products for v in spec.vars):
                raise FurrowError("groove AOVs need --method grooves (geometry has no "
                                  "grooves, only triangles)")
        except FurrowError as e:
            e.file = e.file or req.stage
            raise
        return _render_products(req, stage, delegate, scene, products, outputs, stats_path,
                                time.perf_counter() - t0)


def _render_products(req, stage, delegate, scene, products, outputs, stats_path,
                     load_seconds) -> RenderOutcome:
    stage_path = os.path.abspath(req.stage)
    image, stats, written = None, None, []
    shutter_scenes = {}  # time -> (delegate, scene), shared by the products
    for spec, paths in products:
        cam, cam_path, res = delegate.frame_camera(spec.camera, spec.resolution,
                                                   spec.pixel_aspect, spec.policy)
        rect = data_window_pixels(spec.data_window, *res)
        if req.bucket:
            rect = bucket_rows(rect, *req.bucket)
            if rect[3] <= rect[1]:
                raise FurrowError(f"{req.bucket[1]} buckets are more than the image's "
                                  f"{res[1]} rows")
        times = shutter_times(req, stage, cam_path, spec)
        if stats is None and cam.exposure_scale == 0:  # before the work, as the lights
            scene.warnings.append(f"the camera's linear exposure scale is 0 "
                                  f"({cam_path or 'framing camera'}): the image can only be "
                                  "black")
        rgba, core_stats, render_seconds = None, None, 0.0
        if spec.needs_aovs or not times:  # AOVs are of the frame's instant, unblurred
            rgba, core_stats = _render_view(req, delegate, scene, spec, rect, spec.needs_aovs)
            render_seconds = core_stats["render_seconds"]
        if times:
            t1 = time.perf_counter()
            for t in times:
                if t not in shutter_scenes:
                    d = SceneDelegate(stage, Usd.TimeCode(t), method=req.method,
                                      settings_path=req.settings, index=delegate.index)
                    d.settings.grooves = delegate.settings.grooves
                    shutter_scenes[t] = d, d.translate(
                        spec.camera, spec.resolution, req.effects,
                        section5_footprint=req.section5_footprint)
            load_seconds += time.perf_counter() - t1
            # Summed in shutter order: the same bits on every machine.
            views = [_render_view(req, *shutter_scenes[t], spec, rect, False) for t in times]
            rgba = (sum(v[0].astype(np.float64) for v in views) / len(views)).astype(np.float32)
            render_seconds += sum(v[1]["render_seconds"] for v in views)
            core_stats = core_stats or views[0][1]
        w, h = rect[2] - rect[0], rect[3] - rect[1]
        pixels = assemble_channels(spec, rgba, core_stats.get("aovs"))
        meta = _metadata(req, stage_path, spec, cam, cam_path, scene.mesh_paths,
                         {"render": render_seconds, "load": load_seconds})
        if times:
            meta["furrow:shutterTimes"] = json.dumps(times)
        product = {"outputs": paths, "resolution": [w, h], "camera": cam_path,
                   "channels": spec.channels, "half_channels": spec.half_channels,
                   "compression": spec.compression, "render_seconds": render_seconds,
                   "shutter_times": times}
        if req.bucket:  # the caller stitches the buckets and writes the files
            product.update(pixels=pixels, rect=rect, display=res, metadata=meta)
        else:
            for path in paths:
                write_output(path, product, pixels, rect, res, meta, outputs)
        written.append(product)
        if stats is None:
            if not scene.warnings and not req.bucket and _black_where_covered(rgba):
                scene.warnings.append("every surface the camera sees rendered black (no light "
                                      "reaches it, or its materials reflect none of it)")
            image, stats = rgba, _stats(req, delegate, scene, core_stats, load_seconds, w, h,
                                        cam_path)
            stats["render_seconds"] = render_seconds
        else:
            stats["render_seconds"] += render_seconds
    stats["products"] = written
    if req.frame is not None:
        stats["frame"] = req.frame
    if stats_path and outputs is not None:
        try:
            write_json(outputs.temporary(stats_path), stats)
        except OSError as e:
            raise FurrowError(f"cannot be written ({e.strerror})", file=stats_path,
                              exit_code=EXIT_UNREADABLE) from None
    if outputs is not None:
        outputs.publish()
    warnings = list(scene.ignored.warnings) + list(scene.warnings)
    if scene.ignored.summary():
        warnings.append(scene.ignored.summary())
    return RenderOutcome(image, stats, warnings)


def _black_where_covered(rgba) -> bool:
    """Whether the image has covered pixels and all of them are black: the
    lights that exist reach nothing the camera sees (below every horizon,
    shadowed), which the checks before the render cannot tell. Masks of the
    channels rather than a copy of the covered pixels: ~1 ms instead of ~8
    for 640x360, paid by every frame of a sequence."""
    covered = rgba[..., 3] > 0
    if not covered.any():
        return False
    lit = rgba[..., 0] != 0
    lit |= rgba[..., 1] != 0
    lit |= rgba[..., 2] != 0
    return not (lit & covered).any()


def bucket_rows(rect, index, count) -> tuple:
    """Bucket `index` of `count`: a band of the rectangle's rows (buckets of
    one image tile it exactly; a band may be empty for tiny images)."""
    x0, y0, x1, y1 = rect
    h = y1 - y0
    return x0, y0 + h * index // count, x1, y0 + h * (index + 1) // count


def _render_view(req, delegate, scene, spec, rect, aovs):
    """Render the pixels `rect` of one product's framing of a translated
    scene: (rgba, stats)."""
    cam, _, res = delegate.frame_camera(spec.camera, spec.resolution, spec.pixel_aspect,
                                        spec.policy)
    pixel_filter = pixel_filter_of(req, delegate)
    scene.core.set_camera(cam.cam_to_world, cam.orthographic, list(cam.window), cam.near,
                          cam.far, lens_radius=cam.lens_radius,
                          focus_distance=cam.focus_distance)
    rgba, core_stats = run_interruptible(
        _core.render, scene.core, *res, region=rect, spp=req.spp, seed=req.seed,
        threads=req.threads, progress=req.progress, alf_progress=req.alf_progress,
        adaptive=req.adaptive, jitter=scene.jitter, edge_spp=req.edge_spp, aovs=aovs,
        filter=pixel_filter[0], filter_width=pixel_filter[1])
    if cam.exposure_scale != 1.0:  # UsdGeomCamera's exposure, on the beauty only
        rgba[..., :3] *= cam.exposure_scale
    return rgba, core_stats


def pixel_filter_of(req, delegate) -> tuple:
    """(name, width): --filter over the render settings' furrow:pixelFilter."""
    return req.pixel_filter or delegate.settings.pixel_filter


def shutter_times(req, stage, cam_path, spec) -> list:
    """The times of the shutter samples, [] for an instantaneous frame: the
    centres of motion_samples equal strata of [frame + shutter:open,
    frame + shutter:close] (UsdGeomCamera's offsets, in frames)."""
    if req.motion_samples <= 1 or req.frame is None or not spec.motion_blur:
        return []
    camera = UsdGeom.Camera(stage.GetPrimAtPath(cam_path))
    tc = Usd.TimeCode(req.frame)
    t_open, t_close = camera.GetShutterOpenAttr().Get(tc), camera.GetShutterCloseAttr().Get(tc)
    if not t_close > t_open:
        return []
    n = req.motion_samples
    return [req.frame + t_open + (i + 0.5) * (t_close - t_open) / n for i in range(n)]


def _stats(req, delegate, scene, core_stats, load_seconds, w, h, cam_path) -> dict:
    stats = {
        "render_seconds": core_stats["render_seconds"],
        "load_seconds": load_seconds,
        "threads": core_stats["threads"],
        "spp": req.spp,
        "resolution": [w, h],
        "method": req.method,
        "camera": cam_path,
        "effects": core_stats["effects"],
        "counters": core_stats["counters"],
        "memory_bytes": core_stats["memory_bytes"],
        "adaptive": req.adaptive,
        "edge_spp": req.edge_spp if req.spp == 1 and not req.adaptive else None,
        "pixel_filter": dict(zip(("name", "width"), pixel_filter_of(req, delegate))),
        "section5_footprint": req.section5_footprint or
        delegate.settings.grooves.section5_footprint,
        "memory_estimate_bytes": delegate.budget.total,
        # Why the image can only be black, if it can (docs/input-contract.md).
        "warnings": scene.warnings,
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
            # The builder's cost (cpp/src/geometry): seconds over all grooved
            # meshes (part of load_seconds), and the largest of their peaks.
            "build_seconds": sum(i["build_seconds"] for i in delegate.geometry_info),
            "peak_bytes": max((i["peak_bytes"] for i in delegate.geometry_info), default=0),
        }
    return stats
