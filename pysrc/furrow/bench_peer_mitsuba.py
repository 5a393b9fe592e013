"""Mitsuba 3 as a peer geometry renderer in `furrow bench accuracy --peer
mitsuba`: the same triangles, camera, lights and UsdPreviewSurface BRDF as
furrow's geometry method, rendered by Mitsuba's llvm_ad_rgb variant.

The scene is recorded as the scene delegate hands it to the core
(RecordingScene: every add_mesh / add_material / light / camera call is
kept), so Mitsuba traces exactly the triangles furrow's geometry method
traces, with furrow's light units already applied (light_adapter.py). The
export (peer_scene) is plain numpy; only render() needs Mitsuba, which is
an optional dependency imported on first use (mitsuba_module).

Conventions of the export (docs/accuracy.md, "Mitsuba 3 as a peer"):
- Camera: furrow's window on the plane z = -1 (USD camera: looks down -Z,
  +X right, +Y up) -> a perspective sensor with fov_axis x; Mitsuba's
  camera looks down +Z with +X to the image's left, so its to_world is the
  USD camera-to-world (column convention) times diag(-1, 1, -1).
  Pixel (i, j) covers [i, i+1) x [j, j+1) from the top-left in both, and
  the box filter of radius 0.5 gives each sample to its own pixel, as
  furrow's strata do.
- Lights: distant -> directional (irradiance), point -> point (radiant
  intensity); furrow's per-light diffuse and specular factors (UsdLux
  inputs:diffuse / inputs:specular) are applied by the integrator, which
  evaluates the two lobes separately (Mitsuba's emitters have no such
  factors).
- Materials: UsdPreviewSurface as cpp/src/scene/preview_surface.h
  evaluates it (Storm's GGX, Schlick-Smith, Schlick Fresnel), in a Python
  BSDF, two-sided as furrow renders every surface.
- Direct lighting only (every light sampled once per sample, no
  inter-reflection), as furrow's geometry method renders these stages.
"""
import math
import os
import time
from dataclasses import dataclass, field

import numpy as np

from . import _core
from .errors import FurrowError

VARIANT = "llvm_ad_rgb"
INSTALL_HINT = ("--peer mitsuba needs Mitsuba 3: .venv/bin/pip install mitsuba==3.9.1; its "
                "llvm_ad_rgb variant needs a newer LLVM than Debian 12's 14/15 (apt-get install "
                "libllvm19, then DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so)")
# Samples of one Mitsuba render call at most: a JIT render holds every
# sample's state at once, so a large spp is split into passes of one seed
# each (64 spp at 640x360).
MAX_LANES = 1 << 24

_MESH_ARGS = ("points", "indices", "normals", "uvs", "material", "groove_surface",
              "triangle_materials", "colors", "prototype", "face_counts")
_SURFACE_FIELDS = ("diffuse_color", "specular_color", "emissive_color", "roughness",
                   "metallic", "ior", "opacity", "use_specular_workflow")


class RecordingScene(_core.Scene):
    """A core scene that keeps what the scene delegate puts in it, for the
    export; rendering it is rendering the core scene itself."""

    def __init__(self):
        super().__init__()
        self.meshes, self.materials, self.lights = [], [], []
        self.textured, self.instanced, self.camera = set(), False, None

    def add_mesh(self, *args, **kwargs):
        index = super().add_mesh(*args, **kwargs)
        self.meshes.append(dict(zip(_MESH_ARGS, args), **kwargs))
        return index

    def add_material(self, surface):
        self.materials.append({f: getattr(surface, f) for f in _SURFACE_FIELDS})
        return super().add_material(surface)

    def set_material(self, material, surface):
        super().set_material(material, surface)
        self.materials[material] = {f: getattr(surface, f) for f in _SURFACE_FIELDS}

    def set_material_inputs(self, material, inputs, *args, **kwargs):
        super().set_material_inputs(material, inputs, *args, **kwargs)
        if inputs:
            self.textured.add(material)

    def add_instances(self, prototype, matrices):
        self.instanced = True
        return super().add_instances(prototype, matrices)

    def set_camera(self, cam_to_world, orthographic, window, near, far, lens_radius=0.0,
                   focus_distance=1.0):
        super().set_camera(cam_to_world, orthographic, window, near, far,
                           lens_radius=lens_radius, focus_distance=focus_distance)
        self.camera = dict(cam_to_world=np.array(cam_to_world, np.float64),
                           orthographic=orthographic, window=tuple(window), near=near, far=far,
                           lens_radius=lens_radius)

    def add_distant_light(self, to_light, irradiance, diffuse=1.0, specular=1.0, angle=0.0):
        super().add_distant_light(to_light, irradiance, diffuse, specular, angle)
        self.lights.append(dict(kind="distant", to_light=to_light, irradiance=irradiance,
                                diffuse=diffuse, specular=specular, angle=angle))

    def add_point_light(self, position, intensity, diffuse=1.0, specular=1.0, to_world=(),
                        cone_angle=180.0, cone_softness=0.0, focus=0.0):
        super().add_point_light(position, intensity, diffuse, specular, list(to_world),
                                cone_angle, cone_softness, focus)
        self.lights.append(dict(kind="point", position=position, intensity=intensity,
                                diffuse=diffuse, specular=specular, cone_angle=cone_angle))

    def _other_light(self, kind, method, *args, **kwargs):
        getattr(super(), method)(*args, **kwargs)
        self.lights.append(dict(kind=kind))

    def add_sphere_light(self, *args, **kwargs):
        self._other_light("sphere", "add_sphere_light", *args, **kwargs)

    def add_rect_light(self, *args, **kwargs):
        self._other_light("rect", "add_rect_light", *args, **kwargs)

    def add_disk_light(self, *args, **kwargs):
        self._other_light("disk", "add_disk_light", *args, **kwargs)

    def add_cylinder_light(self, *args, **kwargs):
        self._other_light("cylinder", "add_cylinder_light", *args, **kwargs)

    def add_dome_light(self, *args, **kwargs):
        self._other_light("dome", "add_dome_light", *args, **kwargs)


# -- the export (numpy only) ------------------------------------------------------

@dataclass
class PeerScene:
    width: int
    height: int
    to_world: np.ndarray            # 4x4 column convention, Mitsuba's camera frame
    fov_x: float                    # degrees
    near: float
    far: float
    lights: list = field(default_factory=list)     # Mitsuba emitter dicts + "lobes"
    materials: dict = field(default_factory=dict)  # core id -> BSDF parameters
    meshes: list = field(default_factory=list)     # (material id, positions, faces, normals)


# Mitsuba's camera frame in USD camera coordinates: it looks down +Z with +X
# to the left of the image, USD's down -Z with +X to the right.
_USD_TO_MITSUBA_CAMERA = np.diag([-1.0, 1.0, -1.0, 1.0])


def sensor_parameters(camera: dict, width: int, height: int):
    """(to_world, horizontal fov in degrees) of the perspective sensor that
    shoots furrow's camera rays; refuses what it cannot express."""
    if camera["orthographic"]:
        raise FurrowError("--peer mitsuba: orthographic cameras are not exported")
    if camera["lens_radius"] > 0:
        raise FurrowError("--peer mitsuba: depth of field (fStop > 0) is not exported")
    left, right, bottom, top = camera["window"]
    if not (math.isclose(left, -right, abs_tol=1e-9 * right)
            and math.isclose(bottom, -top, abs_tol=1e-9 * top)):
        raise FurrowError("--peer mitsuba: an off-centre camera window (aperture offsets) is "
                          "not exported")
    if not math.isclose((right - left) / (top - bottom), width / height, rel_tol=1e-6):
        raise FurrowError("--peer mitsuba: non-square pixels are not exported")
    # furrow's matrices are USD's row-vector convention: world = p M.
    to_world = camera["cam_to_world"].T @ _USD_TO_MITSUBA_CAMERA
    return to_world, math.degrees(2 * math.atan(right))


def bsdf_parameters(m: dict) -> dict:
    """The constants of preview_surface.h's evalPreviewSurface for one
    material: the diffuse factor diffuseColor / pi (times 1 - metallic in
    the metallic workflow, times opacity) and the specular colours at normal
    (f0) and grazing (f90) incidence by the spec's two workflows."""
    diffuse = np.array(m["diffuse_color"], np.float64) / math.pi
    if m["use_specular_workflow"]:
        f0, f90 = np.array(m["specular_color"], np.float64), np.ones(3)
    else:
        diffuse *= 1.0 - m["metallic"]
        r = (1.0 - m["ior"]) / (1.0 + m["ior"])
        spec = (1 - m["metallic"]) * np.ones(3) + m["metallic"] * np.array(m["diffuse_color"])
        f0 = (1 - m["metallic"]) * spec * r * r + m["metallic"] * spec
        f90 = spec
    return {"diffuse": diffuse * m["opacity"], "f0": f0, "f90": f90,
            "roughness": max(0.001, float(m["roughness"]))}


def _check_material(m, name):
    if max(m["emissive_color"]) > 0:
        raise FurrowError(f"--peer mitsuba: {name} is emissive (not exported)")
    if not m["roughness"] > 0:
        raise FurrowError(f"--peer mitsuba: {name} is a mirror (roughness 0): direct lighting "
                          "cannot compare it")
    if m["opacity"] < 1:
        raise FurrowError(f"--peer mitsuba: {name} has opacity < 1 (transmission is not "
                          "exported)")


def light_emitters(lights: list, light_paths: list) -> list:
    """Mitsuba emitter dicts of the recorded lights, each with its UsdLux
    diffuse / specular factors under "lobes"; refuses what is not exported,
    naming the light's prim."""
    out = []
    for i, light in enumerate(lights):
        name = light_paths[i] if i < len(light_paths) else "the camera headlight"
        if light["kind"] == "distant" and light["angle"] == 0:
            out.append({"type": "directional",
                        "direction": [-float(c) for c in light["to_light"]],
                        "irradiance": {"type": "rgb", "value": list(map(float,
                                                                        light["irradiance"]))},
                        "lobes": (float(light["diffuse"]), float(light["specular"]))})
        elif light["kind"] == "point" and light["cone_angle"] >= 180:
            out.append({"type": "point", "position": list(map(float, light["position"])),
                        "intensity": {"type": "rgb", "value": list(map(float,
                                                                       light["intensity"]))},
                        "lobes": (float(light["diffuse"]), float(light["specular"]))})
        else:
            what = {"distant": "a DistantLight with angle > 0",
                    "point": "a shaped (ShapingAPI cone) point light"}.get(
                light["kind"], f"a {light['kind']} light")
            raise FurrowError(f"--peer mitsuba exports sharp distant and point lights; this is "
                              f"{what}", prim=name)
    return out


def peer_scene(recorded: RecordingScene, resolution, light_paths=()) -> PeerScene:
    """What Mitsuba renders of a recorded geometry-method scene."""
    w, h = resolution
    if recorded.instanced:
        raise FurrowError("--peer mitsuba: instanced prototypes are not exported")
    to_world, fov = sensor_parameters(recorded.camera, w, h)
    scene = PeerScene(w, h, to_world, fov, float(recorded.camera["near"]),
                      float(recorded.camera["far"]),
                      lights=light_emitters(recorded.lights, list(light_paths)))
    for mesh in recorded.meshes:
        if len(mesh.get("face_counts", ())) or len(mesh.get("colors", ())):
            raise FurrowError("--peer mitsuba: subdivision surfaces and displayColor are not "
                              "exported")
        indices = np.asarray(mesh["indices"], np.int64).reshape(-1, 3)
        tri_mats = np.asarray(mesh.get("triangle_materials", ()), np.int64)
        if not len(tri_mats):
            tri_mats = np.full(len(indices), int(mesh.get("material", -1)))
        points = np.asarray(mesh["points"], np.float64).reshape(-1, 3)
        normals = np.asarray(mesh["normals"], np.float64)
        for mid in np.unique(tri_mats):
            sel = tri_mats == mid
            if len(normals):  # corner normals: one Mitsuba vertex per corner
                pos = points[indices[sel]].reshape(-1, 3)
                faces = np.arange(len(pos)).reshape(-1, 3)
                nrm = normals.reshape(-1, 3, 3)[sel].reshape(-1, 3)
            else:  # flat facets: Mitsuba shades with the face normal
                used, faces = np.unique(indices[sel], return_inverse=True)
                pos, faces, nrm = points[used], faces.reshape(-1, 3), None
            scene.meshes.append((int(mid), pos, faces, nrm))
            if int(mid) not in scene.materials:
                m = recorded.materials[mid] if mid >= 0 else {
                    f: getattr(_core.PreviewSurface(), f) for f in _SURFACE_FIELDS}
                name = f"material {mid}" if mid >= 0 else "the default material"
                if mid in recorded.textured:
                    raise FurrowError(f"--peer mitsuba: {name} is textured (not exported)")
                _check_material(m, name)
                scene.materials[int(mid)] = bsdf_parameters(m)
    return scene


def passes(spp: int, pixels: int) -> list:
    """The spp of each Mitsuba render call for `spp` samples per pixel:
    powers of 4 (the stratified sampler's square counts) of at most
    MAX_LANES samples in all."""
    most = 4 ** max(0, int(math.log(max(1, MAX_LANES // pixels), 4)))
    return [min(most, spp - k) for k in range(0, spp, most)]


# -- Mitsuba ------------------------------------------------------------------------

_MI = None


def mitsuba_module():
    """Mitsuba with its llvm_ad_rgb variant set and furrow's BSDF and
    integrator registered, or FurrowError with how to install it."""
    global _MI
    if _MI is not None:
        return _MI
    try:
        import mitsuba as mi
        mi.set_variant(VARIANT)
    except (ImportError, AttributeError, ValueError) as e:
        raise FurrowError(f"{INSTALL_HINT} ({' '.join(str(e).split())[:160]})") from None
    from .bench_peer_mitsuba_plugins import register
    register()
    _MI = mi
    return mi


def _load(mi, scene: PeerScene, spp: int):
    """The Mitsuba scene, built in memory."""
    d = {"type": "scene",
         "integrator": {"type": "furrow_direct"},
         "sensor": {"type": "perspective", "fov_axis": "x", "fov": scene.fov_x,
                    "near_clip": scene.near, "far_clip": scene.far,
                    "to_world": mi.ScalarTransform4f(scene.to_world.tolist()),
                    "sampler": {"type": "stratified", "sample_count": spp, "jitter": True},
                    "film": {"type": "hdrfilm", "width": scene.width, "height": scene.height,
                             "pixel_format": "rgba", "sample_border": False,
                             "rfilter": {"type": "box"}}}}
    lobes = {}
    for i, e in enumerate(scene.lights):
        key = f"light{i}"
        d[key] = {k: v for k, v in e.items() if k != "lobes"}
        lobes[key] = e["lobes"]
    bsdfs = {mid: mi.load_dict({"type": "furrow_preview_surface",
                                **{k: (v.tolist() if isinstance(v, np.ndarray) else v)
                                   for k, v in p.items()}})
             for mid, p in scene.materials.items()}
    for i, (mid, pos, faces, nrm) in enumerate(scene.meshes):
        props = mi.Properties()
        props["bsdf"] = bsdfs[mid]
        mesh = mi.Mesh(f"mesh{i}", len(pos), len(faces), props, has_vertex_normals=nrm is not None)
        params = mi.traverse(mesh)
        params["vertex_positions"] = mi.Float(pos.astype(np.float32).ravel())
        params["faces"] = mi.UInt32(faces.astype(np.uint32).ravel())
        if nrm is not None:
            params["vertex_normals"] = mi.Float(nrm.astype(np.float32).ravel())
        params.update()
        d[f"mesh{i}"] = mesh
    loaded = mi.load_dict(d)
    loaded.integrator().lobes = {e.id(): lobes[e.id()] for e in loaded.emitters()}
    return loaded


class MitsubaPeer:
    """One exported scene, rendered at any spp: a warm-up render (scene
    upload, tracing and JIT compilation) of each pass size, then the timed
    render."""

    def __init__(self, scene: PeerScene, threads=0):
        self.mi = mitsuba_module()
        import drjit as dr
        self.dr = dr
        dr.set_thread_count(threads or os.cpu_count() or 1)
        self.scene = scene
        self.loaded = _load(self.mi, scene, 1)
        self.warm = set()

    def _pass(self, spp, seed):
        img = self.mi.render(self.loaded, spp=spp, seed=seed)
        return np.array(img, np.float32)  # waits for the kernel

    def render(self, spp: int, seed: int = 0):
        """(RGBA image (H, W, 4) float32, render seconds): the mean of the
        passes, one seed each, timed after their warm-up."""
        sizes = passes(spp, self.scene.width * self.scene.height)
        for s in set(sizes) - self.warm:
            self._pass(s, seed)
            self.warm.add(s)
        t0 = time.perf_counter()
        total = sum(self._pass(s, seed * 65536 + k) * s for k, s in enumerate(sizes))
        seconds = time.perf_counter() - t0
        return total / spp, seconds


# -- the benchmark's peer curve -------------------------------------------------------

LABEL = f"mitsuba {VARIANT}"
# The two geometry renders agree when Mitsuba's error against furrow's
# reference, at the sweep's largest spp, is at most this times furrow's own
# geometry render's at that spp: both errors are noise plus, for Mitsuba,
# any difference between the renderers, so a ratio of 1.5 bounds that
# difference by about the noise (sqrt(1.5^2 - 1) = 1.1 times it).
AGREE_RATIO = 1.5


def plain_peer_scene(stage_path, camera, resolution):
    """The stage without its grooves, exported: Mitsuba's plain render of
    the same view. In the session layer (the files are untouched) each
    grooved mesh loses GrooveSurfaceAPI, as in `furrow bench overhead`, and
    gets subdivisionScheme none: the grooves method renders a grooved mesh
    as its polygons, not as USD's default Catmull-Clark surface."""
    from pxr import Usd, UsdGeom

    from .bench_overhead import _without_grooves
    from .delegate import SceneDelegate
    from .stage_io import open_stage
    stage = open_stage(stage_path)
    grooved = [p for p in stage.Traverse() if p.HasAPI("GrooveSurfaceAPI")]
    _without_grooves(stage)
    with Usd.EditContext(stage, stage.GetSessionLayer()):
        for prim in grooved:
            UsdGeom.Mesh(prim).GetSubdivisionSchemeAttr().Set(UsdGeom.Tokens.none)
    recorded = RecordingScene()
    scene = SceneDelegate(stage, Usd.TimeCode.EarliestTime()).translate(camera, resolution,
                                                                        core=recorded)
    return peer_scene(recorded, scene.resolution, scene.light_paths)


def sweep(peer: MitsubaPeer, spps, reference, errors, bar, timed):
    """(spp, render seconds, rel. RMSE, max abs error) of each Mitsuba
    render of the sweep, seed 0 as furrow's sweep; bar: the benchmark's
    progress (step, advance); timed: the benchmark's rule for seconds
    (bench.fastest: quick renders repeated, as furrow's are)."""
    out = []
    for spp in spps:
        bar.step(f"{LABEL} {spp} spp")
        image, seconds = timed(lambda: peer.render(spp))
        out.append((spp, seconds) + tuple(errors(image, reference)))
        bar.advance()
    return out


def agreement(geometry: dict, mitsuba: dict) -> dict:
    """Whether Mitsuba's geometry render agrees with furrow's within their
    noise: {spp: rel. RMSE} of each against furrow's reference, compared at
    the largest spp both rendered."""
    spp = max(set(geometry) & set(mitsuba))
    ratio = mitsuba[spp] / geometry[spp]
    return {"spp": spp, "furrow_error": geometry[spp], "mitsuba_error": mitsuba[spp],
            "ratio": ratio, "agree": ratio <= AGREE_RATIO}


def gain_against_faster(grooves_seconds, entries: dict) -> dict:
    """The time gain at equal error against the faster geometry renderer:
    entries {renderer: (seconds at equal error or None, longest seconds)};
    a renderer that does not reach the target counts as its longest render
    (a lower bound on its time, so the gain is then a lower bound too)."""
    best = min(entries, key=lambda k: entries[k][0] if entries[k][0] else entries[k][1])
    seconds, longest = entries[best]
    return {"renderer": best, "seconds": seconds or longest, "reached": seconds is not None,
            "time_gain": (seconds or longest) / grooves_seconds}


def throughput(geometry: dict, mitsuba: dict) -> dict:
    """furrow geometry render seconds / Mitsuba's at each spp both rendered."""
    return {spp: geometry[spp] / mitsuba[spp] for spp in sorted(set(geometry) & set(mitsuba))}
