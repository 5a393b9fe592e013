"""furrow bench reference: the grooves method at 1 spp against the geometry
method at a high spp (default 4096) on whole stages, each seen four ways:

  stage          the stage's own camera and lights
  ortho          an orthographic camera straight down on the grooved meshes
  grazing-view   a perspective camera 10 degrees above the grooved meshes
  grazing-light  the stage's camera, its lights replaced by one sharp
                 distant light 10 degrees above the surface

Views and the light are added in a layer over the stage (its lights
deactivated there for grazing-light), never written into it. The error is
the relative RMSE per pixel over the pixels the reference covers (as in
`furrow bench accuracy`); issue 9's acceptance asks <= 2% (goal 1%) on
fig15, fig16, default and scratches. Beside it, the same over the interior:
pixels both images cover wholly, with their 8 neighbours (the outline,
where the geometry method also shows the grooves' notches in the mesh's
border, left out).
"""
import dataclasses
import math
import os
import tempfile
import time

import numpy as np

from .errors import FurrowError

VARIANTS = ("stage", "ortho", "grazing-view", "grazing-light")
GRAZING_DEG = 10.0  # elevation above the surface of the grazing camera and light


def add_reference_parser(kinds):
    p = kinds.add_parser("reference", help="grooves at 1 spp vs geometry at 4096 spp, 4 views",
                         description=__doc__.split("\n\n", 1)[1])
    p.add_argument("stages", nargs="+", metavar="STAGE", help="USD stages")
    p.add_argument("--res", nargs=2, type=int, default=(128, 72), metavar=("W", "H"),
                   help="resolution (default 128 72)")
    p.add_argument("--reference-spp", type=int, default=4096, metavar="N",
                   help="geometry method samples per pixel (default 4096)")
    p.add_argument("--variants", default=",".join(VARIANTS), metavar="LIST",
                   help=f"comma-separated, of {', '.join(VARIANTS)} (default all)")
    p.add_argument("--out", metavar="FILE.json", help="also write the figures as JSON")
    p.set_defaults(func=_run)


def _frame(stage):
    """(centre, up, a horizontal axis, radius) of the grooved meshes' world
    bounds, in the stage's up axis."""
    from pxr import Gf, Usd, UsdGeom
    cache = UsdGeom.BBoxCache(Usd.TimeCode.EarliestTime(), [UsdGeom.Tokens.default_,
                                                              UsdGeom.Tokens.render])
    box = None
    for prim in stage.Traverse():
        if prim.IsA(UsdGeom.Mesh) and prim.HasAPI("GrooveSurfaceAPI"):
            b = cache.ComputeWorldBound(prim).ComputeAlignedRange()
            box = b if box is None else Gf.Range3d.GetUnion(box, b)
    if box is None or box.IsEmpty():
        raise FurrowError("no grooved mesh (GrooveSurfaceAPI) to frame",
                          file=stage.GetRootLayer().realPath)
    lo, hi = np.array(box.GetMin()), np.array(box.GetMax())
    up = np.array([0.0, 0.0, 1.0]) if UsdGeom.GetStageUpAxis(stage) == "Z" else \
        np.array([0.0, 1.0, 0.0])
    side = np.array([1.0, 0.0, 0.0])
    return 0.5 * (lo + hi), up, side, 0.5 * float(np.linalg.norm(hi - lo))


def _look_at(eye, target, up):
    """A camera-to-world matrix (USD rows) looking from eye at target."""
    from pxr import Gf
    z = eye - target
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return Gf.Matrix4d(*x, 0, *y, 0, *z, 0, *eye, 1)


def _variant_layer(stage_path, variant, res, folder) -> tuple:
    """(layer path, camera path or None) of one variant over the stage."""
    from pxr import Sdf, Usd, UsdGeom, UsdLux

    from .stage_io import open_stage
    if variant == "stage":
        return stage_path, None
    root = open_stage(stage_path).GetRootLayer()
    path = os.path.join(folder, f"{os.path.basename(stage_path)}.{variant}.usda")
    layer = Sdf.Layer.CreateNew(path)
    layer.subLayerPaths.append(os.path.abspath(stage_path))
    for key in ("upAxis", "metersPerUnit", "renderSettingsPrimPath", "defaultPrim"):
        if root.pseudoRoot.HasInfo(key):
            layer.pseudoRoot.SetInfo(key, root.pseudoRoot.GetInfo(key))
    over = Usd.Stage.Open(layer)
    centre, up, side, radius = _frame(over)
    cam_path = None
    if variant in ("ortho", "grazing-view"):
        cam_path = "/FurrowBench/Camera"
        cam = UsdGeom.Camera.Define(over, cam_path)
        cam.CreateClippingRangeAttr((0.01 * radius, 100.0 * radius))
        aspect = res[0] / res[1]
        if variant == "ortho":
            eye = centre + up * 4.0 * radius
            ahead = np.cross(up, side)
            cam.CreateProjectionAttr(UsdGeom.Tokens.orthographic)
            width = 1.6 * radius  # in scene units; apertures are tenths of a unit
            cam.CreateHorizontalApertureAttr(10.0 * width)
            cam.CreateVerticalApertureAttr(10.0 * width / aspect)
            m = _look_at(eye, centre, ahead)
        else:
            e = math.radians(GRAZING_DEG)
            back = -np.cross(up, side)
            eye = centre + (back * math.cos(e) + up * math.sin(e)) * 1.25 * radius
            cam.CreateFocalLengthAttr(35.0)
            cam.CreateHorizontalApertureAttr(36.0)
            cam.CreateVerticalApertureAttr(36.0 / aspect)
            m = _look_at(eye, centre, up)
        cam.MakeMatrixXform().Set(m)
    if variant == "grazing-light":
        for prim in over.Traverse():
            if prim.HasAPI(UsdLux.LightAPI):
                over.OverridePrim(prim.GetPath()).SetActive(False)
        light = UsdLux.DistantLight.Define(over, "/FurrowBench/GrazingSun")
        light.CreateIntensityAttr(3.0)
        light.CreateAngleAttr(0.0)  # sharp (UsdLux's default is 0.53 degrees: soft, sampled)
        e = math.radians(GRAZING_DEG)
        to_light = side * math.cos(e) * 0.8 + np.cross(up, side) * math.cos(e) * 0.6 + \
            up * math.sin(e)
        # A distant light shines along its -Z: its +Z is the direction towards it.
        light.MakeMatrixXform().Set(_look_at(centre + to_light, centre, up))
    layer.Save()
    return path, cam_path


def interior_error(image, reference) -> float:
    """Relative RMSE over the pixels wholly covered in both images whose 8
    neighbours are too."""
    full = (image[..., 3] >= 1.0) & (reference[..., 3] >= 1.0)
    inner = full.copy()
    inner[1:, :] &= full[:-1, :]
    inner[:-1, :] &= full[1:, :]
    inner[:, 1:] &= full[:, :-1]
    inner[:, :-1] &= full[:, 1:]
    inner[0, :] = inner[-1, :] = False
    inner[:, 0] = inner[:, -1] = False
    if not inner.any():
        return float("nan")
    from .bench import errors
    masked = reference.copy()
    masked[~inner, 3] = 0.0  # errors() weighs the pixels the reference covers
    return errors(image, masked)[0]


def _measure(stage_path, variant, args, folder) -> dict:
    from .bench import errors
    from .render import RenderRequest, render
    path, cam = _variant_layer(stage_path, variant, tuple(args.res), folder)
    base = RenderRequest(stage=path, outputs=[], camera=cam, resolution=tuple(args.res))
    t0 = time.perf_counter()
    grooves = render(base)
    tg = time.perf_counter() - t0
    t0 = time.perf_counter()
    reference = render(dataclasses.replace(base, method="geometry", spp=args.reference_spp,
                                           seed=1))
    tr = time.perf_counter() - t0
    err, peak = errors(grooves.image, reference.image)
    return {"stage": stage_path, "variant": variant, "relative_rmse": err, "max_abs": peak,
            "interior_relative_rmse": interior_error(grooves.image, reference.image),
            "grooves_seconds": tg, "reference_seconds": tr,
            "section5_footprints": grooves.stats["counters"].get("section5_footprints", 0),
            "edge_pixels": grooves.stats["counters"].get("edge_pixels", 0)}


def _run(args) -> int:
    variants = [v.strip() for v in args.variants.split(",") if v.strip()]
    bad = [v for v in variants if v not in VARIANTS]
    if bad or not variants:
        raise FurrowError(f"--variants: unknown {', '.join(bad) or '(none)'}; "
                          f"choose from {', '.join(VARIANTS)}")
    if args.reference_spp < 1 or min(args.res) < 1:
        raise FurrowError("--reference-spp and --res must be positive")
    rows = []
    print(f"grooves 1 spp vs geometry {args.reference_spp} spp at {args.res[0]}x{args.res[1]}, "
          "relative RMSE per pixel (target <= 2%)", flush=True)
    with tempfile.TemporaryDirectory(prefix="furrow-bench-reference-") as folder:
        for stage_path in args.stages:
            for variant in variants:
                r = _measure(stage_path, variant, args, folder)
                rows.append(r)
                print(f"  {os.path.basename(stage_path):16s} {variant:14s} "
                      f"{100 * r['relative_rmse']:6.2f}%  interior "
                      f"{100 * r['interior_relative_rmse']:5.2f}%  (grooves "
                      f"{r['grooves_seconds']:.2f} s, "
                      f"reference {r['reference_seconds']:.1f} s, "
                      f"{r['section5_footprints']} section-5 footprints)", flush=True)
    worst = max(rows, key=lambda r: r["relative_rmse"])
    print(f"worst: {os.path.basename(worst['stage'])} {worst['variant']} "
          f"{100 * worst['relative_rmse']:.2f}%")
    if args.out:
        from .outputs import publish_json
        publish_json(args.out, {"resolution": list(args.res),
                                "reference_spp": args.reference_spp, "rows": rows})
    return 0
