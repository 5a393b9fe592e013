"""furrow bench instancing: N native instances of one 100k-triangle
prototype, rendered by `furrow render` in a child process each, for two
counts (default 100 and 10,000): render and load seconds, memory_bytes from
--stats, the child's peak resident memory and its whole wall time (process
start to exit: Python, pxr and furrow imported, the stage written out).
Issue 11's target: the large count under 2 GB and within 2x the time of the
small one; the time ratio is printed three ways: render only, load + render
(--stats), whole process (docs/conventions.md "Instancing" has the
figures)."""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, Vt

_HELP = __doc__


def prototype_mesh(stage, path, cells=224):
    """A bumpy square of 2 cells^2 triangles (cells = 224: 100,352)."""
    n = cells + 1
    u, v = np.meshgrid(np.linspace(-0.5, 0.5, n), np.linspace(-0.5, 0.5, n), indexing="ij")
    z = 0.05 * np.sin(12 * u) * np.cos(12 * v)
    pts = np.stack([u, v, z], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(cells), np.arange(cells), indexing="ij")
    a = (i * n + j).ravel()
    quads = np.stack([a, a + n, a + n + 1, a + 1], -1)
    mesh = UsdGeom.Mesh.Define(stage, path)
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(pts.astype(np.float32)))
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(quads), 4, np.int32)))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(quads.ravel().astype(np.int32)))
    return 2 * cells * cells


def write_stage(path, count: int) -> int:
    """count instances on a square grid filling the same 10 x 10 area, seen
    from above by an orthographic camera; returns the prototype's triangles."""
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    stage.CreateClassPrim("/Prototypes")
    UsdGeom.Xform.Define(stage, "/Prototypes/Tile")
    tris = prototype_mesh(stage, "/Prototypes/Tile/Geom")  # an instance's root is not drawn
    side = math.ceil(math.sqrt(count))
    pitch = 10.0 / side
    UsdGeom.Xform.Define(stage, "/World")
    world = stage.GetRootLayer().GetPrimAtPath("/World")
    with Sdf.ChangeBlock():  # authored as specs: 10,000 prims in a second
        for k in range(count):
            spec = Sdf.PrimSpec(world, f"I{k}", Sdf.SpecifierDef, "Xform")
            spec.referenceList.Prepend(Sdf.Reference(primPath="/Prototypes/Tile"))
            spec.instanceable = True
            m = Gf.Matrix4d().SetScale(pitch * 0.9)
            m.SetTranslateOnly(Gf.Vec3d((k % side + 0.5) * pitch - 5,
                                        (k // side + 0.5) * pitch - 5, 0))
            Sdf.AttributeSpec(spec, "xformOp:transform", Sdf.ValueTypeNames.Matrix4d).default = m
            Sdf.AttributeSpec(spec, "xformOpOrder", Sdf.ValueTypeNames.TokenArray,
                              Sdf.VariabilityUniform).default = ["xformOp:transform"]
    cam = UsdGeom.Camera.Define(stage, "/World/Camera")
    cam.CreateProjectionAttr(UsdGeom.Tokens.orthographic)
    cam.CreateHorizontalApertureAttr(110.0)
    cam.CreateVerticalApertureAttr(110.0)
    UsdGeom.XformCommonAPI(cam).SetTranslate(Gf.Vec3d(0, 0, 10))
    light = UsdLux.DistantLight.Define(stage, "/World/Sun")
    UsdGeom.XformCommonAPI(light).SetRotate(Gf.Vec3f(30, 20, 0))
    stage.GetRootLayer().Save()
    return tris


def run_one(stage_path, res, threads, edge_spp) -> dict:
    stats_path = str(stage_path) + ".json"
    cmd = [sys.executable, "-m", "furrow.cli", "render", str(stage_path), "-o",
           str(stage_path) + ".exr", "--res", str(res[0]), str(res[1]), "--stats", stats_path,
           "--threads", str(threads), "--edge-spp", str(edge_spp)]
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read()
    if proc.returncode != 0:
        raise RuntimeError(f"render failed: {err.strip()}")
    stats = json.load(open(stats_path))
    return {"render_seconds": stats["render_seconds"], "load_seconds": stats["load_seconds"],
            "memory_bytes": stats["memory_bytes"], "instances": stats["instances"],
            "prototypes": stats["prototypes"], "peak_rss_bytes": usage.ru_maxrss * 1024,
            "edge_pixels": stats["counters"]["edge_pixels"], "process_seconds": wall}


def bench(counts=(100, 10000), res=(640, 480), threads=0, edge_spp=1, folder=None) -> dict:
    folder = folder or tempfile.mkdtemp(prefix="furrow-bench-instancing-")
    out = {"resolution": list(res), "edge_spp": edge_spp, "runs": []}
    for count in counts:
        path = os.path.join(folder, f"instances-{count}.usda")
        out["prototype_triangles"] = write_stage(path, count)
        run = run_one(path, res, threads, edge_spp)
        run["count"] = count
        out["runs"].append(run)
    small, large = out["runs"][0], out["runs"][-1]
    out["render_time_ratio"] = large["render_seconds"] / small["render_seconds"]
    out["total_time_ratio"] = ((large["render_seconds"] + large["load_seconds"]) /
                               (small["render_seconds"] + small["load_seconds"]))
    out["process_time_ratio"] = large["process_seconds"] / small["process_seconds"]
    return out


def add_instancing_parser(kinds):
    p = kinds.add_parser("instancing", help="N instances of a 100k-triangle prototype",
                         description=_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--counts", nargs=2, type=int, default=[100, 10000], metavar=("SMALL", "LARGE"))
    p.add_argument("--res", nargs=2, type=int, default=[640, 480], metavar=("W", "H"))
    p.add_argument("--threads", type=int, default=0, help="worker threads (default: all cores)")
    p.add_argument("--edge-spp", type=int, default=1, metavar="N",
                   help="furrow render --edge-spp (default 1: off; 10,000 tiles make most "
                   "pixels coverage edges, which would time antialiasing, not instancing)")
    p.add_argument("--out", metavar="FILE.json", help="also write the figures as JSON")
    p.set_defaults(func=_run)


def _run(args) -> int:
    result = bench(tuple(args.counts), tuple(args.res), args.threads, args.edge_spp)
    for r in result["runs"]:
        print(f"{r['count']:>6} instances: render {r['render_seconds']:.2f} s, load "
              f"{r['load_seconds']:.2f} s, process {r['process_seconds']:.2f} s, peak RSS {r['peak_rss_bytes'] / 2**20:.0f} MiB, "
              f"meshes {r['memory_bytes']['meshes'] / 2**20:.1f} MiB, BVH "
              f"{r['memory_bytes']['bvh'] / 2**20:.1f} MiB, {r['prototypes']} prototype(s), "
              f"{r['edge_pixels']} edge pixels")
    print(f"render time ratio {result['render_time_ratio']:.2f}, with loading "
          f"{result['total_time_ratio']:.2f}, whole process {result['process_time_ratio']:.2f}")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(result, f, indent=2)
    return 0
