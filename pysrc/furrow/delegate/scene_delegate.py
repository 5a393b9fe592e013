"""Walk a stage once and translate each prim family with its adapter.

The delegate owns the mapping from prims to core objects (materials by path,
meshes in traversal order), which is what an incremental re-sync would
update later. Only prims that are imageable, visible at the render time and
not of purpose proxy/guide are rendered.
"""
from dataclasses import dataclass, field

from pxr import Usd, UsdGeom

from .. import _core
from ..errors import FurrowError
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


class SceneDelegate:
    """method: "grooves" hands groove data to the core's per-footprint
    algorithm; "geometry" builds the same grooved surface as triangles
    (furrow.geometry), the reference for the grooves method."""

    def __init__(self, stage: Usd.Stage, time=Usd.TimeCode.EarliestTime(), method="grooves",
                 settings_path=None):
        self.stage = stage
        self.time = time
        self.method = method
        self.chordal_tolerance = 1e-3
        self.geometry_info = []  # method "geometry": furrow.geometry info per grooved mesh
        self.xform_cache = UsdGeom.XformCache(time)
        self.settings = find_render_settings(stage, settings_path)

    # -- camera and resolution -------------------------------------------------
    def _camera_prim(self, camera_path):
        path = camera_path or self.settings.camera_path
        if path:
            prim = self.stage.GetPrimAtPath(path)
            if not prim or not prim.IsA(UsdGeom.Camera):
                raise FurrowError("is not a UsdGeomCamera prim", prim=path)
            return prim
        prim = next((p for p in self.stage.Traverse() if p.IsA(UsdGeom.Camera)), None)
        if prim is None:
            raise FurrowError("the stage has no camera; add a UsdGeomCamera or pass --camera")
        return prim

    def _resolution(self, resolution):
        res = tuple(resolution or self.settings.resolution or DEFAULT_RESOLUTION)
        if len(res) != 2 or min(res) < 1:
            raise FurrowError(f"invalid resolution {res}")
        return res

    def frame_camera(self, camera_path=None, resolution=None, pixel_aspect=1.0,
                     policy="expandAperture"):
        """(CameraData, camera prim path, resolution) of one image: a render
        product frames the same translated scene with its own camera."""
        res = self._resolution(resolution)
        cam_prim = self._camera_prim(camera_path)
        cam = translate_camera(UsdGeom.Camera(cam_prim), self.time, *res, pixel_aspect, policy)
        return cam, str(cam_prim.GetPath()), res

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
        cam, cam_path, res = self.frame_camera(camera_path, resolution)
        core.set_camera(cam.cam_to_world, cam.orthographic, list(cam.window), cam.near, cam.far)
        out = TranslatedScene(core, cam, cam_path, res, jitter=self.method == "geometry")
        materials = MaterialTable(core)
        for prim in self.stage.Traverse():
            if prim.IsA(UsdGeom.Mesh):
                if not self._renderable(prim):
                    continue
                self._add_mesh(core, prim, materials)
                out.mesh_paths.append(str(prim.GetPath()))
            elif prim.GetTypeName() in LIGHT_ADAPTERS:
                LIGHT_ADAPTERS[prim.GetTypeName()](core, prim, self.time, self.xform_cache)
                out.light_paths.append(str(prim.GetPath()))
        return out

    def _add_mesh(self, core, prim, materials: MaterialTable):
        try:
            data = translate_mesh(UsdGeom.Mesh(prim), self.time, self.xform_cache,
                                  self._uv_primvar(prim))
        except FurrowError as e:
            e.file = e.file or self.stage.GetRootLayer().identifier
            raise
        material = materials.bound_to(prim)
        gdata = None
        if prim.HasAPI("GrooveSurfaceAPI") and len(data.uvs):
            gdata = read_groove_surface(self.stage, prim, materials, material, self.time)
        if gdata is None:
            core.add_mesh(data.points, data.indices, data.normals, data.uvs, material=material)
        elif self.method == "geometry":
            from ..geometry import build_groove_geometry
            geo = build_groove_geometry(data, gdata, self.chordal_tolerance)
            self.geometry_info.append(geo.info)
            core.add_mesh(geo.points, geo.indices, geo.normals, geo.uvs, material=material,
                          triangle_materials=geo.triangle_materials)
        else:
            core.add_mesh(data.points, data.indices, data.normals, data.uvs, material=material,
                          groove_surface=add_groove_surface(core, gdata, str(prim.GetPath())))

    def _uv_primvar(self, prim) -> str:
        attr = prim.GetAttribute("groove:uvPrimvar")
        return (attr.Get() if attr and attr.HasValue() else None) or "st"
