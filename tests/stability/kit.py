"""Shared helpers of the stability suite (issue 5): groove surfaces built
straight into the core (the per-footprint kernel through the bindings),
small whole renders from stages, the checks every output must pass, and the
physical radiance bound of the acceptance.

Conventions: texture space (U, V, W), W = the surface normal; directions are
unit and point away from the surface (towards the viewer or the light).
`direction(theta, phi)` has polar angle theta from W and azimuth phi from +U.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from furrow import _core

RATIO_SLACK = 1e-6   # the contract: sum r_i <= 1 + 1e-6


def examples(n):
    """Hypothesis example count: n in `make test`; FURROW_STABILITY_SCALE=k
    multiplies it (k = 50 for a deep hunt); FURROW_STABILITY_RANDOM=1 makes
    the runs random instead of derandomized (docs/numerics.md)."""
    return max(1, int(n * float(os.environ.get("FURROW_STABILITY_SCALE", "1"))))


def derandomize():
    return not os.environ.get("FURROW_STABILITY_RANDOM")


def direction(theta_deg, phi_deg=0.0):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return [math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)]


# ---------------------------------------------------------------------------
# Groove surfaces straight into the core
# ---------------------------------------------------------------------------

@dataclass
class Surface:
    """Flat arrays of one groove surface (the groove adapter's output)."""
    profiles: list                      # (N_i, 2) arrays (b, w)
    paths: list                         # (M_j, 2) arrays (u, v)
    path_profiles: list = None          # per path, default 0
    scales: list = None                 # per path: number or (M_j,) array
    cubic: bool = False
    periodic: bool = False
    repeat: bool = False
    grid: tuple = (0, 0)
    surface_material: int = 0
    facet_materials: list = field(default=None)  # per profile: (N_i - 1,) ids

    def arrays(self):
        prof = [np.asarray(p, np.float64).reshape(-1, 2) for p in self.profiles]
        paths = [np.asarray(p, np.float64).reshape(-1, 2) for p in self.paths]
        fm = self.facet_materials or [np.full(len(p) - 1, 1 + i) for i, p in enumerate(prof)]
        scales = self.scales or [1.0] * len(paths)
        sc = [np.broadcast_to(np.asarray(s, np.float64), (len(p),)) for s, p in zip(scales, paths)]
        return dict(
            profile_points=np.concatenate(prof),
            profile_counts=np.array([len(p) for p in prof], np.int32),
            facet_materials=np.concatenate(fm).astype(np.int32),
            path_points=np.concatenate(paths),
            path_counts=np.array([len(p) for p in paths], np.int32),
            path_profiles=np.array(self.path_profiles or [0] * len(paths), np.int32),
            path_scales=np.concatenate(sc),
            path_cubic=np.full(len(paths), int(self.cubic), np.int32),
            path_periodic=np.full(len(paths), int(self.periodic), np.int32))

    def build(self, disabled=(), tolerance=0.25, max_oversampling=4):
        """(scene, surface index); raises ValueError for data the core refuses."""
        scene = _core.Scene()
        _core.set_groove_settings(scene, disabled=list(disabled),
                                  oversampling_tolerance=tolerance,
                                  max_oversampling=max_oversampling)
        a = self.arrays()
        idx = _core.add_groove_surface(
            scene, a["profile_points"], a["profile_counts"], a["facet_materials"],
            a["path_points"], a["path_counts"], a["path_profiles"], a["path_scales"],
            a["path_cubic"], a["path_periodic"], grid=tuple(self.grid), repeat=self.repeat,
            surface_material=self.surface_material)
        return scene, idx


def as_stored(points):
    """Path vertices as the core stores them: float32, the schema's own
    precision (groove_data.h), widened back to double."""
    return np.asarray(points, np.float32).astype(np.float64)


def parallel_paths(count, u0=0.0, u1=1.0, v0=-0.1, v1=1.1, offset=(0.0, 0.0)):
    """Grooves along +v at u = u0 + (k + 0.5) (u1 - u0) / count."""
    u = u0 + (np.arange(count) + 0.5) * (u1 - u0) / count
    ou, ov = offset
    return [np.array([(x + ou, v0 + ov), (x + ou, v1 + ov)]) for x in u]


def evaluate(scene, idx, F, A1, A2, E, lights=()):
    return _core.evaluate_footprint(scene, idx, list(map(float, F)), list(map(float, A1)),
                                    list(map(float, A2)), list(map(float, E)),
                                    [list(map(float, l)) for l in lights])


def check_footprint(res, nlights, *, conserving=False, what=""):
    """The per-footprint properties of issue 5: finite outputs, r >= 0,
    sum r_view <= 1 + 1e-6, every lit part inside the visible part, unit
    normals facing up (heightfield facets). conserving: the footprint sees one
    group of parallel grooves, so the ratios tile it (sum r_view = 1)."""
    if res is None:
        return
    r, rl, n = res["r_view"], res["r_lit"], res["normal"]
    assert rl.shape == (len(r), nlights), what
    assert np.all(np.isfinite(r)) and np.all(np.isfinite(rl)) and np.all(np.isfinite(n)), what
    assert np.all(r >= 0) and np.all(rl >= 0), (what, r, rl)
    assert r.sum() <= 1 + RATIO_SLACK, (what, r.sum())
    assert np.all(rl.sum(axis=0) <= 1 + RATIO_SLACK), (what, rl.sum(axis=0))
    assert np.all(rl <= r[:, None] + 1e-12), what
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-9), (what, n)
    assert np.all(n[:, 2] >= -1e-12), (what, n)  # a heightfield has no overhangs
    if conserving:
        assert abs(r.sum() - 1) <= RATIO_SLACK, (what, r.sum())


def moments(res, transform=None):
    """Order-free summary of a footprint's facets, continuous when a facet's
    ratio goes to 0 (so two evaluations that split the facets differently
    compare): sum r_view, sum r_view n, sum r_view n n^T, the groove coverage,
    and the same for each light's r_lit. transform maps normals first (e.g. a
    rotation back to a reference layout)."""
    if res is None:
        return None
    n = res["normal"] if transform is None else np.array([transform(v) for v in res["normal"]])
    out = []
    for w in [res["r_view"]] + [res["r_lit"][:, k] for k in range(res["r_lit"].shape[1])]:
        out += [w.sum(), *(w[:, None] * n).sum(0),
                *(w[:, None, None] * n[:, :, None] * n[:, None, :]).sum(0)[np.triu_indices(3)]]
    out.append(groove_coverage(res))
    return np.array(out)


def groove_coverage(res):
    return 0.0 if res is None else float(res["r_view"][~res["ground"]].sum())


# ---------------------------------------------------------------------------
# Physical radiance bound
# ---------------------------------------------------------------------------

def _sphere_normals(n=4000):
    """Fibonacci points on the upper hemisphere plus the pole."""
    i = np.arange(n) + 0.5
    z = i / n
    phi = i * math.pi * (3 - math.sqrt(5))
    r = np.sqrt(1 - z * z)
    return np.concatenate([np.stack([r * np.cos(phi), r * np.sin(phi), z], 1), [[0, 0, 1]]])


def _cap(h, n=600, max_angle=0.05):
    """Normals in a small cap around the half vector h, where the GGX lobe
    peaks (a mirror-like lobe is narrower than the hemisphere sampling)."""
    h = np.asarray(h, float) / np.linalg.norm(h)
    a = np.array([1.0, 0, 0]) if abs(h[0]) < 0.9 else np.array([0, 1.0, 0])
    t = np.cross(h, a)
    t /= np.linalg.norm(t)
    b = np.cross(h, t)
    k = np.arange(n) + 0.5
    ang = max_angle * np.sqrt(k / n)
    phi = k * math.pi * (3 - math.sqrt(5))
    out = (np.cos(ang)[:, None] * h + np.sin(ang)[:, None] * (np.cos(phi)[:, None] * t
                                                            + np.sin(phi)[:, None] * b))
    return np.concatenate([[h], out])


def facet_bound(material, e, l):
    """max over facet normals n of (diffuse + specular)(n, e, l) per channel:
    the most radiance, per unit irradiance of a light towards l, that any
    facet of this UsdPreviewSurface can send towards e (the BRDF times
    cos(n, l), as PreviewSurface.evaluate returns it). The sum of the facets'
    r_lit is at most 1, so a footprint's reflected radiance is at most E times
    the largest of these over its materials (plus emission, times r_view
    summing to <= 1). Sampled densely over the hemisphere and finely around
    the half vector; a 2 % margin covers the sampling and float rounding."""
    e = np.asarray(e, float) / np.linalg.norm(e)
    l = np.asarray(l, float) / np.linalg.norm(l)
    normals = _sphere_normals()
    h = e + l
    if np.linalg.norm(h) > 1e-9:
        normals = np.concatenate([normals, _cap(h), _cap(h, max_angle=0.5)])
    best = np.zeros(3)
    for n in normals:
        d, s = material.evaluate(list(n), list(e), list(l))
        best = np.maximum(best, np.array(d) + np.array(s))
    return best * 1.02 + 1e-6


def preview(diffuse=(0.6, 0.5, 0.4), roughness=0.5, specular=None, metallic=0.0, emissive=None,
            ior=1.5):
    p = _core.PreviewSurface()
    p.diffuse_color = list(diffuse)
    p.roughness = roughness
    p.metallic = metallic
    p.ior = ior
    if specular is not None:
        p.use_specular_workflow = True
        p.specular_color = list(specular)
    if emissive is not None:
        p.emissive_color = list(emissive)
    return p


def radiance_bound(materials, e, l, irradiance):
    """Per-channel bound for one distant light of irradiance E towards l and
    an orthographic view towards e (both world space)."""
    b = np.zeros(3)
    for m in materials:
        b = np.maximum(b, facet_bound(m, e, l) * irradiance + np.array(m.emissive_color))
    return b


def check_image(img, bound, what=""):
    """Finite pixels in [0, bound], alpha in [0, 1]."""
    assert np.all(np.isfinite(img)), what
    rgb = img[..., :3]
    assert rgb.min() >= 0, (what, rgb.min())
    excess = rgb - np.asarray(bound, float)
    assert excess.max() <= 0, (what, rgb.reshape(-1, 3).max(0), bound)
    assert img[..., 3].min() >= 0 and img[..., 3].max() <= 1 + 1e-6, what


# ---------------------------------------------------------------------------
# Small whole renders
# ---------------------------------------------------------------------------

@dataclass
class RenderCase:
    """A grooved plane [-1, 1]^2 (st = [0, 1]^2 affinely unless st_offset /
    st_scale say otherwise) under an orthographic camera looking at `target`
    from direction `view` (theta, phi) in degrees (world = texture frame up to
    the UV scale: +X = +u, +Y = +v, +Z = W), lit by one distant light of
    irradiance `irradiance` from `light` (theta, phi), or `light_dir` given
    exactly (for a light exactly on the horizon)."""
    profile: object
    paths: list
    view: tuple = (0.0, 0.0)
    light: tuple = (45.0, 180.0)
    light_dir: tuple = None
    irradiance: float = 3.0
    frame: float = 0.6                   # scene units framed by the camera
    target: tuple = (0.0, 0.0, 0.0)
    st_offset: tuple = (0.0, 0.0)
    st_scale: float = 1.0
    size: float = 1.0                    # plane half-size, scene units
    curve: str = "linear"
    wrap: str = "nonperiodic"
    scales: list = None
    uv_wrap: str = "none"
    base: dict = field(default_factory=lambda: dict(diffuseColor=(0.6, 0.5, 0.4),
                                                    roughness=0.5))
    facets: list = field(default_factory=list)   # facet materials (preview kwargs)
    facet_material_indices: list = None
    res: tuple = (16, 16)
    spp: int = 1

    def stage(self, path):
        from pxr import Gf, Sdf, UsdGeom, UsdLux
        from furrow import authoring
        from stagekit import bind, new_stage, preview_material
        stage = new_stage(path)
        m = UsdGeom.Mesh.Define(stage, "/World/Plane")
        s = self.size
        m.CreatePointsAttr([(-s, -s, 0), (s, -s, 0), (s, s, 0), (-s, s, 0)])
        m.CreateFaceVertexCountsAttr([4])
        m.CreateFaceVertexIndicesAttr([0, 1, 2, 3])
        ou, ov = self.st_offset
        k = self.st_scale
        pv = UsdGeom.PrimvarsAPI(m).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                                  UsdGeom.Tokens.faceVarying)
        pv.Set([(ou, ov), (ou + k, ov), (ou + k, ov + k), (ou, ov + k)])
        bind(m, preview_material(stage, "/World/Mat", **self.base))
        cam = UsdGeom.Camera.Define(stage, "/World/Cam")
        cam.CreateProjectionAttr(UsdGeom.Tokens.orthographic)
        cam.CreateHorizontalApertureAttr(self.frame * 10)
        cam.CreateVerticalApertureAttr(self.frame * 10 * self.res[1] / self.res[0])
        d = np.array(direction(*self.view))
        target = np.array(self.target, float)
        eye = target + d * 5.0
        cam.CreateClippingRangeAttr(Gf.Vec2f(0.01, 100.0))
        up = (0, 0, 1) if abs(d[2]) < 0.99 else (0, 1, 0)
        look = Gf.Matrix4d().SetLookAt(Gf.Vec3d(*eye), Gf.Vec3d(*target), Gf.Vec3d(*up))
        cam.AddTransformOp().Set(look.GetInverse())
        light = UsdLux.DistantLight.Define(stage, "/World/Sun")
        light.CreateIntensityAttr(self.irradiance)
        light.CreateNormalizeAttr(True)
        light.CreateAngleAttr(0.0)
        light.CreateSpecularAttr(1.0)
        to_light = self.to_light()
        # Light +Z (towards the light) = to_light: an exact orthonormal frame.
        z = to_light
        x = np.cross([0, 1.0, 0] if abs(z[1]) < 0.9 else [1.0, 0, 0], z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        light.AddTransformOp().Set(Gf.Matrix4d(*x, 0, *y, 0, *z, 0, 0, 0, 0, 1))
        mats = [preview_material(stage, f"/World/Facet{i}", **kw).GetPath()
                for i, kw in enumerate(self.facets)]
        prof = authoring.define_profile(stage, "/World/Grooves/Profile", self.profile,
                                        materials=mats,
                                        facet_material_indices=self.facet_material_indices)
        gset = authoring.define_groove_set(stage, "/World/Grooves/Set", self.paths, [prof],
                                           type=self.curve, wrap=self.wrap, scales=self.scales)
        authoring.apply_groove_surface(m.GetPrim(), [gset], uv_wrap=self.uv_wrap)
        stage.Save()
        return stage

    def to_light(self):
        if self.light_dir is not None:
            v = np.array(self.light_dir, float)
            return v / np.linalg.norm(v)
        return np.array(direction(*self.light))

    def materials(self):
        return [preview(**_core_kwargs(kw)) for kw in [self.base] + list(self.facets)]

    def bound(self):
        l = self.to_light()
        if l[2] <= 0:
            return np.array([m.emissive_color for m in self.materials()]).max(0) + 1e-6
        return radiance_bound(self.materials(), direction(*self.view), l, self.irradiance)

    def render(self, tmp_path, name="case", **kw):
        from furrow.render import RenderRequest, render
        path = unique_path(tmp_path, name)
        self.stage(path)
        out = render(RenderRequest(stage=str(path), outputs=[], resolution=self.res,
                                   spp=self.spp, **kw))
        return out.image, out.stats

    def check(self, tmp_path, name="case", **kw):
        """Render and apply the acceptance: finite pixels in [0, bound]."""
        img, stats = self.render(tmp_path, name, **kw)
        check_image(img, self.bound(), what=name)
        return img, stats


def unique_path(folder, name, suffix=".usda"):
    """A new file name: USD keeps every layer it opened, so CreateNew on the
    same identifier twice in one process fails."""
    from pxr import Sdf
    path, k = folder / f"{name}{suffix}", 1
    while path.exists() or Sdf.Layer.Find(str(path)):
        path, k = folder / f"{name}-{k}{suffix}", k + 1
    return path


def _core_kwargs(kw):
    out = {}
    for k, v in kw.items():
        key = {"diffuseColor": "diffuse", "specularColor": "specular",
               "emissiveColor": "emissive"}.get(k, k)
        out[key] = v
    if "useSpecularWorkflow" in out:
        if not out.pop("useSpecularWorkflow"):
            out.pop("specular", None)
        else:
            out.setdefault("specular", (0.0, 0.0, 0.0))
    return out


# ---------------------------------------------------------------------------
# The command line, in a child process (a crash or hang fails the test, not
# the suite); several renders per child to pay the pxr import once.
# ---------------------------------------------------------------------------

_CLI_BATCH = r"""
import contextlib, io, json, os, sys, traceback
from furrow import cli
for argv in json.loads(sys.argv[1]):
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            rc = cli.main(argv)
    except SystemExit as e:
        rc = e.code
    except BaseException:
        rc, err = "traceback", io.StringIO(traceback.format_exc())
    print(json.dumps({"rc": rc, "stderr": err.getvalue()}), flush=True)
"""


def cli_batch(argvs, env=None, timeout=120):
    """Run `furrow ARGV` for each argv in one child interpreter; returns one
    dict per argv: rc (int, or "traceback" for an uncaught exception) and
    stderr. A crash (signal) or a hang raises AssertionError naming the last
    argv that completed."""
    import json
    import subprocess
    import sys
    full = dict(os.environ, **(env or {}))
    p = subprocess.run([sys.executable, "-c", _CLI_BATCH, json.dumps(argvs)], env=full,
                       capture_output=True, text=True, timeout=timeout)
    lines = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]
    assert p.returncode == 0 and len(lines) == len(argvs), (
        f"child exited {p.returncode} after {len(lines)} of {len(argvs)} renders "
        f"(next: {argvs[len(lines)] if len(lines) < len(argvs) else None}): {p.stderr[-2000:]}")
    return lines
