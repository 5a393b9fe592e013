"""Walk a stage once and translate each prim family with its adapter.

The delegate owns the mapping from prims to core objects (materials by path,
meshes in traversal order), which is what an incremental re-sync would
update later. Only prims that are imageable, visible at the render time and
not of purpose proxy/guide are rendered.
"""
from dataclasses import dataclass, field

from pxr import Sdf, Usd, UsdGeom

from .. import _core
from ..contract import MAX_PIXELS_PER_SIDE
from ..errors import FurrowError
from ..resources import BYTES_PER_FACE_VERTEX, BYTES_PER_PIXEL, MemoryBudget
from ..usd_arrays import array_length
from .camera_adapter import CameraData, translate_camera
from .groove_adapter import add_groove_surface, read_groove_surface
from .light_adapter import ADAPTERS as LIGHT_ADAPTERS
from .material_adapter import MaterialTable
from .mesh_adapter import translate_mesh
from .render_settings_adapter import find_render_settings

DEFAULT_RESOLUTION = (512, 512)


@dataclass
class TranslatedScene:
    core: object                 # furrow._core.Scene
    camera: CameraData
    camera_path: str
    resolution: tuple
    mesh_paths: list = field(default_factory=list)
    # Point-sampled (the geometry method): pixel samples are jittered within
    # their strata. The grooves method integrates each stratum instead.
    jitter: bool = False
    light_paths: list = field(default_factory=list)
    # Why the image can only be black (no lights, zero emission), if it can.
    warnings: list = field(default_factory=list)


class SceneDelegate:
    """method: "grooves" hands groove data to the core's per-footprint
    algorithm; "geometry" builds the same grooved surface as triangles
    (furrow.geometry), the reference for the grooves method."""

    def __init__(self, stage: Usd.Stage, time=Usd.TimeCode.EarliestTime(), method="grooves"):
        self.stage = stage
        self.time = time
        self.method = method
        self.chordal_tolerance = 1e-3
        self.geometry_info = []  # method "geometry": furrow.geometry info per grooved mesh
        self.xform_cache = UsdGeom.XformCache(time)
        self.settings = find_render_settings(stage)
        # Estimated bytes of the big allocations, refused above the limit
        # before they are made (resources.py).
        self.budget = MemoryBudget()

    # -- camera and resolution -------------------------------------------------
    def _camera_prim(self, camera_path):
        path = camera_path or self.settings.camera_path
        if path:
            source = "--camera" if camera_path else "the render settings' camera"
            prim = self.stage.GetPrimAtPath(path) if Sdf.Path.IsValidPathString(path) else None
            if not prim:
                raise FurrowError(f"no prim at this path ({source})", prim=path)
            if not prim.IsA(UsdGeom.Camera):
                kind = prim.GetTypeName() or "untyped prim"
                raise FurrowError(f"is a {kind}, not a UsdGeomCamera ({source})", prim=path)
            return prim
        prim = next((p for p in self.stage.Traverse() if p.IsA(UsdGeom.Camera)), None)
        if prim is None:
            raise FurrowError("the stage has no camera; add a UsdGeomCamera or pass --camera")
        return prim

    def _resolution(self, resolution):
        res = tuple(resolution or self.settings.resolution or DEFAULT_RESOLUTION)
        if len(res) != 2 or not all(1 <= n <= MAX_PIXELS_PER_SIDE for n in res):
            raise FurrowError(f"resolution {' x '.join(map(str, res))} is outside the allowed "
                              f"range [1, {MAX_PIXELS_PER_SIDE}] pixels per side")
        return res

    # -- geometry, lights, materials -------------------------------------------
    def _renderable(self, prim) -> bool:
        img = UsdGeom.Imageable(prim)
        if img.ComputeVisibility(self.time) == UsdGeom.Tokens.invisible:
            return False
        return img.ComputePurpose() not in (UsdGeom.Tokens.proxy, UsdGeom.Tokens.guide)

    def translate(self, camera_path=None, resolution=None, effects=None) -> TranslatedScene:
        core = _core.Scene()
        gs = self.settings.grooves.with_overrides(effects or {})
        _core.set_groove_settings(core, disabled=sorted(gs.disabled),
                                  oversampling_tolerance=gs.oversampling_tolerance,
                                  max_oversampling=gs.max_oversampling,
                                  footprint_filter=gs.footprint_filter)
        self.chordal_tolerance = gs.chordal_tolerance
        res = self._resolution(resolution)
        source = "--res" if resolution else "the render settings' resolution"
        self.budget.add(res[0] * res[1] * BYTES_PER_PIXEL,
                        f"{res[0]}x{res[1]} image buffers ({source})")
        cam_prim = self._camera_prim(camera_path)
        cam = translate_camera(UsdGeom.Camera(cam_prim), self.time, *res)
        core.set_camera(cam.cam_to_world, cam.orthographic, list(cam.window), cam.near, cam.far)
        out = TranslatedScene(core, cam, str(cam_prim.GetPath()), res,
                              jitter=self.method == "geometry")
        materials = MaterialTable(core)
        emitting = False  # some light sends light (non-zero emission and response)
        for prim in self.stage.Traverse():
            if prim.IsA(UsdGeom.Mesh):
                if not self._renderable(prim):
                    continue
                self._add_mesh(core, prim, materials)
                out.mesh_paths.append(str(prim.GetPath()))
            elif prim.GetTypeName() in LIGHT_ADAPTERS:
                emitting |= LIGHT_ADAPTERS[prim.GetTypeName()](core, prim, self.time,
                                                                self.xform_cache)
                out.light_paths.append(str(prim.GetPath()))
        out.warnings = self._black_image_warnings(out, emitting, materials)
        return out

    @staticmethod
    def _black_image_warnings(out: TranslatedScene, emitting: bool,
                              materials: MaterialTable) -> list:
        """The scene cannot light anything: no light with non-zero emission
        and response, and no emissive material."""
        if emitting or materials.any_emissive or not out.mesh_paths:
            return []
        why = ("every light has zero emission or zero diffuse and specular response"
               if out.light_paths else "the stage has no DistantLight or SphereLight")
        return [f"{why} and no material is emissive: the image can only be black"]

    def _add_mesh(self, core, prim, materials: MaterialTable):
        self.budget.add(array_length(prim, "faceVertexIndices") * BYTES_PER_FACE_VERTEX,
                        "the mesh's triangles", prim=str(prim.GetPath()),
                        prop="faceVertexIndices")
        try:
            data = translate_mesh(UsdGeom.Mesh(prim), self.time, self.xform_cache,
                                  self._uv_primvar(prim))
        except FurrowError as e:
            e.file = e.file or self.stage.GetRootLayer().identifier
            raise
        material = materials.bound_to(prim)
        gdata = None
        if prim.HasAPI("GrooveSurfaceAPI") and len(data.uvs):
            gdata = read_groove_surface(self.stage, prim, materials, material, self.budget)
        if gdata is None:
            core.add_mesh(data.points, data.indices, data.normals, data.uvs, material=material)
        elif self.method == "geometry":
            from ..geometry import build_groove_geometry
            try:
                geo = build_groove_geometry(data, gdata, self.chordal_tolerance,
                                            budget=self.budget)
            except FurrowError as e:
                e.prim = e.prim or str(prim.GetPath())
                raise
            self.geometry_info.append(geo.info)
            core.add_mesh(geo.points, geo.indices, geo.normals, geo.uvs, material=material,
                          triangle_materials=geo.triangle_materials)
        else:
            core.add_mesh(data.points, data.indices, data.normals, data.uvs, material=material,
                          groove_surface=add_groove_surface(core, gdata, str(prim.GetPath())))

    def _uv_primvar(self, prim) -> str:
        attr = prim.GetAttribute("groove:uvPrimvar")
        return (attr.Get() if attr and attr.HasValue() else None) or "st"
