"""Walk a stage once and translate each prim family with its adapter.

The delegate owns the mapping from prims to core objects (materials by path,
meshes in traversal order, prototypes), which is what an incremental
re-sync would update later. A prim is rendered when it is active, loaded,
visible at the render time and not of purpose proxy or guide (with its
subtree: "render over proxy, never guide"). Native instances and
PointInstancers become core prototypes placed by transforms
(instance_adapter). What is not rendered is recorded in `ignored`.
"""
from dataclasses import dataclass, field

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdShade

from .. import _core
from ..contract import MAX_PIXELS_PER_SIDE
from ..errors import FurrowError
from ..resources import BYTES_PER_FACE_VERTEX, BYTES_PER_PIXEL, MemoryBudget
from ..stage_index import StageIndex
from ..usd_arrays import array_length
from .camera_adapter import CameraData, framing_camera, translate_camera, translate_gf_camera
from .gprim_adapter import BUILDERS as GPRIM_BUILDERS, translate_gprim
from .groove_adapter import add_groove_surface, read_groove_surface
from .ignored import Ignored
from .instance_adapter import (Group, Proto, as_matrix, binding_key, compose,
                               instancer_placements, merged_placements)
from .light_adapter import ADAPTERS as LIGHT_ADAPTERS, light_emits
from .material_adapter import MaterialTable
from .mesh_adapter import flattened, translate_mesh
from .render_settings_adapter import find_render_settings
from .skel_adapter import pose_skinned_meshes
from .subdiv_adapter import add_subdiv, translate_subdiv

DEFAULT_RESOLUTION = (512, 512)

# Prim types that hold no geometry of their own (or are read through another
# prim: subsets by their mesh, shaders by their material).
_STRUCTURAL = {"", "Scope", "Xform", "Material", "Shader", "NodeGraph", "GeomSubset", "Camera",
               "RenderSettings", "RenderProduct", "RenderVar", "RenderPass", "SkelRoot",
               "Skeleton", "SkelAnimation", "BlendShape", "GrooveProfile", "GrooveSet"}
_SUBDIVIDED = ("catmullClark", "loop")


@dataclass
class TranslatedScene:
    core: object                 # furrow._core.Scene
    camera: CameraData
    camera_path: str             # None: the framing camera (the stage has none)
    resolution: tuple
    mesh_paths: list = field(default_factory=list)
    # Point-sampled (the geometry method): pixel samples are jittered within
    # their strata. The grooves method integrates each stratum instead.
    jitter: bool = False
    light_paths: list = field(default_factory=list)
    # Why the image can only be black (no lights, zero emission), if it can.
    warnings: list = field(default_factory=list)
    ignored: Ignored = field(default_factory=Ignored)
    instances: int = 0
    prototypes: int = 0


class SceneDelegate:
    """method: "grooves" hands groove data to the core's per-footprint
    algorithm; "geometry" builds the same grooved surface as triangles
    (furrow.geometry), the reference for the grooves method."""

    def __init__(self, stage: Usd.Stage, time=Usd.TimeCode.EarliestTime(), method="grooves",
                 settings_path=None, index: StageIndex = None):
        self.stage = stage
        # The one traversal of the stage (stage_index.py), shared with the
        # caller's validation when it passes its own.
        self.index = index or StageIndex(stage)
        self.time = time
        self.method = method
        self.chordal_tolerance = 1e-3
        self.geometry_info = []  # method "geometry": furrow.geometry info per grooved mesh
        self.xform_cache = UsdGeom.XformCache(time)
        self.settings = find_render_settings(stage, settings_path, self.index)
        self.ignored = Ignored()
        self._warned_framing = False  # one warning per render, not per product
        # Estimated bytes of the big allocations, refused above the limit
        # before they are made (resources.py).
        self.budget = MemoryBudget()

    # -- camera and resolution -------------------------------------------------
    def _camera_prim(self, camera_path):
        """The camera to render through, or None when the stage has none."""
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
        return next(iter(self.index.scene_prims_of(UsdGeom.Camera)), None)

    def _resolution(self, resolution):
        res = tuple(resolution or self.settings.resolution or DEFAULT_RESOLUTION)
        if len(res) != 2 or not all(1 <= n <= MAX_PIXELS_PER_SIDE for n in res):
            raise FurrowError(f"resolution {' x '.join(map(str, res))} is outside the allowed "
                              f"range [1, {MAX_PIXELS_PER_SIDE}] pixels per side")
        return res

    def frame_camera(self, camera_path=None, resolution=None, pixel_aspect=1.0,
                     policy="expandAperture"):
        """(CameraData, camera prim path or None, resolution) of one image: a
        render product frames the same translated scene with its own camera.
        Without a camera in the stage, the bounds are framed from the front
        (as usdrecord does), with a warning."""
        res = self._resolution(resolution)
        cam_prim = self._camera_prim(camera_path)
        if cam_prim is None:
            if not self._warned_framing:
                self.ignored.warn("the stage has no camera: framing its bounds from the front "
                                  "(as usdrecord does)")
                self._warned_framing = True
            cam = translate_gf_camera(framing_camera(self.stage, self.time), *res, pixel_aspect,
                                      policy)
            return cam, None, res
        cam = translate_camera(UsdGeom.Camera(cam_prim), self.time, *res, pixel_aspect, policy)
        return cam, str(cam_prim.GetPath()), res

    # -- the walk ----------------------------------------------------------------
    def _pruned(self, prim, names) -> bool:
        """Invisible, guide and proxy prims are skipped with their subtree.
        names: the prim's authored property names (one call for what would
        be two attribute reads on every prim): unauthored, visibility is
        inherited and purpose default, which prune nothing."""
        if "visibility" not in names and "purpose" not in names:
            return False
        img = UsdGeom.Imageable(prim)
        if not img:
            return False
        if img.GetVisibilityAttr().Get(self.time) == UsdGeom.Tokens.invisible:
            return True
        return img.GetPurposeAttr().Get() in (UsdGeom.Tokens.proxy, UsdGeom.Tokens.guide)

    def _gather(self, root, world: bool) -> Group:
        """The gprims and placements under root (root included), with
        transforms relative to root; lights are read in the world only."""
        group = Group()
        root_inv = np.eye(4) if world else np.linalg.inv(
            as_matrix(self.xform_cache.GetLocalToWorldTransform(root)))
        def rel(p):
            m = as_matrix(self.xform_cache.GetLocalToWorldTransform(p))
            return m if world else m @ root_inv
        # The world is the stage's default traversal, of which the index
        # keeps the prims this walk acts on; an instance's subtree is walked
        # through its instance proxies.
        it = self.index.walk_scene() if world else iter(
            Usd.PrimRange(root, Usd.TraverseInstanceProxies(Usd.PrimDefaultPredicate)))
        instances = []  # the world's native instances: (placement number, Gf matrix)
        for prim in it:
            names = prim.GetAuthoredPropertyNames()
            if self._pruned(prim, names):
                it.PruneChildren()
                continue
            # In the world, instances are known by path (one call for two).
            path = prim.GetPath() if world else None
            prototype = self._world_instances.get(path) if world else \
                prim.IsInstance() and prim != root and str(prim.GetPrototype().GetPath())
            if prototype:
                proto = self._native_proto(prim, prototype, path or prim.GetPath(), names)
                if world:  # the index holds no prim inside an instance: nothing to prune
                    instances.append((len(group.placements),
                                      self.xform_cache.GetLocalToWorldTransform(prim)))
                    group.placements.append((proto, None))
                else:
                    group.placements.append((proto, rel(prim)[None]))
                    it.PruneChildren()
                continue
            kind = prim.GetTypeName()
            if prim.IsA(UsdGeom.PointInstancer):
                to_root = rel(prim)
                for proto_prim, mats in instancer_placements(prim, self.time):
                    group.placements.append((self._instancer_proto(proto_prim),
                                             compose(mats, to_root[None])))
                it.PruneChildren()
            elif prim.IsA(UsdGeom.Mesh) or kind in GPRIM_BUILDERS:
                group.gprims.append((prim, rel(prim)))
            elif kind in LIGHT_ADAPTERS:
                if world:
                    self._lights.append(prim)
                else:
                    self.ignored.add(f"{kind} inside an instance prototype", prim)
            elif (kind not in _STRUCTURAL and prim.IsA(UsdGeom.Imageable)) or \
                    (prim.HasAPI("LightAPI") and kind not in LIGHT_ADAPTERS):
                self.ignored.add(f"prim type {kind}", prim)
                if prim.IsA(UsdGeom.Gprim):
                    it.PruneChildren()
        if instances:  # their matrices converted at once (as_matrix's values)
            mats = np.array([m for _, m in instances], np.float64).reshape(-1, 1, 4, 4)
            for (k, _), m in zip(instances, mats):
                group.placements[k] = (group.placements[k][0], m)
        return group

    def _native_proto(self, inst, proto_path: str, path, names) -> Proto:
        """The core prototype of a native instance (at path, of the USD
        prototype at proto_path): the prototype's gprims as the instance
        proxies resolve their materials (names: the instance's authored
        property names)."""
        first = self._templates.get(proto_path)
        if first is None:
            first = self._templates[proto_path] = inst
        key = (proto_path, None)
        if self._bound_at(path, names):  # bindings above the instance may differ per instance
            rels = [p.GetPath().MakeRelativePath(first.GetPath()) for p, _ in
                    self._template_group(first).gprims]
            key = (proto_path, tuple(binding_key(self.stage.GetPrimAtPath(path.AppendPath(r)))
                                     for r in rels))
        if key not in self._protos:
            self._protos[key] = self._make_proto(
                self._template_group(first) if inst == first else self._gather(inst, False))
        return self._protos[key]

    def _bound_at(self, path, names=None) -> bool:
        """Whether the prim at path or an ancestor has material bindings
        (direct or collection-based, both material:binding relationships):
        only then can instance proxies of one prototype resolve to
        different materials. names: the prim's authored property names,
        when read; ancestors are looked up by path, cached."""
        if path in self._binds:
            return self._binds[path]
        if names is None:
            names = self.stage.GetPrimAtPath(path).GetAuthoredPropertyNames()
        prim = None
        bound = False
        for n in names:
            if n.startswith("material:binding"):
                prim = prim or self.stage.GetPrimAtPath(path)
                if prim.GetRelationship(n):
                    bound = True
                    break
        parent = path.GetParentPath()
        result = bound or (parent != Sdf.Path.absoluteRootPath and self._bound_at(parent))
        self._binds[path] = result
        return result

    def _template_group(self, inst) -> Group:
        path = str(inst.GetPath())
        if path not in self._groups:
            self._groups[path] = self._gather(inst, False)
        return self._groups[path]

    def _instancer_proto(self, prim) -> Proto:
        key = str(prim.GetPath())
        if key not in self._protos:
            self._protos[key] = self._make_proto(self._gather(prim, False))
        return self._protos[key]

    def _make_proto(self, group: Group) -> Proto:
        core_id = None
        if group.gprims:
            core_id = self._core.add_prototype()
            self._prototypes += 1
            for prim, m in group.gprims:
                self._add_gprim(prim, m, core_id)
        return Proto(core_id, group.placements)

    def _place(self, proto: Proto, mats: np.ndarray):
        if proto.core_id is not None:  # zero-scale (hidden) instances are skipped
            self._instances += self._core.add_instances(proto.core_id, mats)
        for child, local in proto.placements:
            self._place(child, compose(local, mats))

    # -- translation -------------------------------------------------------------
    def translate(self, camera_path=None, resolution=None, effects=None,
                  core=None, section5_footprint=None) -> TranslatedScene:
        """core: the _core.Scene to fill (default a new one; the Mitsuba
        peer passes one that records what it is given, bench_peer_mitsuba);
        section5_footprint: --section5-footprint over the render settings'."""
        core = self._core = _core.Scene() if core is None else core
        gs = self.settings.grooves.with_overrides(effects or {}, section5_footprint)
        _core.set_groove_settings(core, disabled=sorted(gs.disabled),
                                  oversampling_tolerance=gs.oversampling_tolerance,
                                  max_oversampling=gs.max_oversampling,
                                  footprint_filter=gs.footprint_filter,
                                  max_depth=gs.max_depth,
                                  glossy_directions=gs.glossy_directions,
                                  section5_footprint=gs.section5_footprint)
        self.chordal_tolerance = gs.chordal_tolerance
        cam, cam_path, res = self.frame_camera(camera_path, resolution)
        source = "--res" if resolution else "the render settings' resolution"
        self.budget.add(res[0] * res[1] * BYTES_PER_PIXEL,
                        f"{res[0]}x{res[1]} image buffers ({source})")
        if cam_path is not None:
            shutter = UsdGeom.Camera(self.stage.GetPrimAtPath(cam_path))
            if shutter.GetShutterCloseAttr().Get(self.time) != shutter.GetShutterOpenAttr().Get(
                    self.time):
                self.ignored.add("Camera shutter interval (motion blur only with "
                                 "--motion-samples)", shutter.GetPrim())
        core.set_camera(cam.cam_to_world, cam.orthographic, list(cam.window), cam.near, cam.far,
                        lens_radius=cam.lens_radius, focus_distance=cam.focus_distance)
        out = TranslatedScene(core, cam, cam_path, res,
                              jitter=self.method == "geometry", ignored=self.ignored)
        for error in self.stage.GetCompositionErrors():  # missing layers, references, payloads
            self.ignored.warn(" ".join(str(error).split()))
        if pose_skinned_meshes(self.stage, self.time, self.index):
            self.index = StageIndex(self.stage)  # baking edited the stage (its session layer)
        self._materials = MaterialTable(core, self.ignored)
        self._mesh_paths, self._lights = out.mesh_paths, []
        self._protos, self._templates, self._groups, self._binds = {}, {}, {}, {}
        # Every instance's path -> its prototype's (those inside prototypes
        # have prototype paths, which no prim of the world has).
        self._world_instances = {inst.GetPath(): str(proto.GetPath())
                                 for proto in self.stage.GetPrototypes()
                                 for inst in proto.GetInstances()}
        self._instances = self._prototypes = 0
        world = self._gather(self.stage.GetPseudoRoot(), True)
        for prim, m in world.gprims:
            self._add_gprim(prim, m, -1)
        for proto, mats in merged_placements(world.placements):
            self._place(proto, mats)
        emitting = False  # some light sends light (non-zero emission and response)
        for prim in self._lights:
            LIGHT_ADAPTERS[prim.GetTypeName()](core, prim, self.time, self.xform_cache,
                                               self.ignored)
            emitting |= light_emits(prim, self.time)
            out.light_paths.append(str(prim.GetPath()))
        if not out.light_paths:
            self._camera_light(cam)
            emitting = True
        out.instances, out.prototypes = self._instances, self._prototypes
        out.warnings = self._black_image_warnings(out, emitting, self._materials)
        return out

    @staticmethod
    def _black_image_warnings(out: TranslatedScene, emitting: bool,
                              materials: MaterialTable) -> list:
        """The scene cannot light anything: no light with non-zero emission
        and response, and no emissive material."""
        if emitting or materials.any_emissive or not out.mesh_paths:
            return []
        return ["every light has zero emission or zero diffuse and specular response and no "
                "material is emissive: the image can only be black"]

    def _camera_light(self, cam: CameraData):
        """usdrecord's camera light: a headlight from the camera. Irradiance
        pi makes a white Lambert surface facing the camera exactly white,
        as Storm's simple lighting shades it."""
        m = Gf.Matrix4d(cam.cam_to_world)
        to_light = m.TransformDir(Gf.Vec3d(0, 0, 1)).GetNormalized()
        self._core.add_distant_light(list(to_light), [np.pi] * 3, 1.0, 1.0)
        self.ignored.warn("the stage has no lights: lighting it with a camera headlight "
                          "(as usdrecord does)")

    def _add_gprim(self, prim, matrix, prototype: int):
        m = Gf.Matrix4d(*matrix.ravel().tolist())
        try:
            if prim.IsA(UsdGeom.Mesh):
                self._add_mesh(prim, m, prototype)
            else:
                data = translate_gprim(prim, self.time, m)
                self._add_triangles(prim, data, self._material_of(prim, data.colors), None,
                                    prototype)
        except FurrowError as e:
            e.file = e.file or self.stage.GetRootLayer().identifier
            raise
        self._mesh_paths.append(str(prim.GetPath()))

    def _material_of(self, prim, colors) -> int:
        material = self._materials.bound_to(prim)
        if material < 0 and len(colors):
            return self._materials.display_color_material()
        return material

    def _add_mesh(self, prim, matrix, prototype: int):
        self.budget.add(array_length(prim, "faceVertexIndices") * BYTES_PER_FACE_VERTEX,
                        "the mesh's triangles", prim=str(prim.GetPath()),
                        prop="faceVertexIndices")
        mesh = UsdGeom.Mesh(prim)
        scheme = str(mesh.GetSubdivisionSchemeAttr().Get(self.time))
        grooved = prim.HasAPI("GrooveSurfaceAPI")
        if scheme == "loop":
            self.ignored.add("subdivisionScheme loop (rendered as catmullClark)", prim)
        authored = mesh.GetSubdivisionSchemeAttr().HasAuthoredValue()
        if scheme in _SUBDIVIDED and grooved and authored:
            # Grooves are defined on the polygons (docs/grooves.md): only an
            # authored scheme, not USD's catmullClark default, is a request.
            self.ignored.add("subdivision of a grooved mesh (rendered as its cage)", prim)
        if not _double_sided(mesh, self.time):
            self.ignored.add("doubleSided = false (rendered two-sided)", prim)
        self._unmodelled_mesh_attributes(mesh, scheme)
        material = self._materials.bound_to(prim)
        uv = self._uv_primvar(prim, material)
        if scheme in _SUBDIVIDED and not grooved:
            data = translate_subdiv(mesh, self.time, matrix, uv)
            if material < 0 and len(data.colors):
                material = self._materials.display_color_material()
            faces = self._materials.face_materials(prim, len(data.face_counts), self.time)
            add_subdiv(self._core, data, material, faces, prototype)
            return
        data = translate_mesh(mesh, self.time, self.xform_cache, uv, matrix=matrix)
        if material < 0 and len(data.colors):
            material = self._materials.display_color_material()
        faces = self._materials.face_materials(prim, len(mesh.GetFaceVertexCountsAttr()
                                                         .Get(self.time)), self.time)
        self._add_triangles(prim, data, material, faces, prototype)

    def _unmodelled_mesh_attributes(self, mesh, scheme):
        """Authored mesh attributes that change what Storm draws but not what
        furrow draws, named once."""
        prim = mesh.GetPrim()
        velocities = mesh.GetVelocitiesAttr()
        if velocities.HasAuthoredValue() and len(velocities.Get(self.time) or []):
            self.ignored.add("Mesh velocities (no motion blur)", prim)
        if scheme in _SUBDIVIDED:
            fvli = mesh.GetFaceVaryingLinearInterpolationAttr()
            if fvli.HasAuthoredValue() and fvli.Get() not in ("cornersPlus1", "cornersOnly"):
                self.ignored.add(f"faceVaryingLinearInterpolation {fvli.Get()} (corners pinned)",
                                 prim)
            rule = mesh.GetTriangleSubdivisionRuleAttr()
            if rule.HasAuthoredValue() and rule.Get() == "smooth":
                self.ignored.add("triangleSubdivisionRule smooth (catmullClark's rule)", prim)
        opacity = UsdGeom.PrimvarsAPI(prim).GetPrimvar("displayOpacity")
        if opacity and opacity.HasAuthoredValue():
            values = flattened(opacity, self.time)
            if values is not None and len(values) and min(values) < 1:
                self.ignored.add("displayOpacity < 1 (rendered opaque)", prim)

    def _add_triangles(self, prim, data, material, face_materials, prototype: int):
        core = self._core
        tri_mats = face_materials[data.tri_face] if face_materials is not None \
            else np.zeros(0, np.int32)
        if len(data.indices) == 0:
            return
        gdata = None
        if prim.HasAPI("GrooveSurfaceAPI") and len(data.uvs):
            gdata = read_groove_surface(self.stage, prim, self._materials, material,
                                        self.budget, self.time)
        if gdata is None:
            core.add_mesh(data.points, data.indices, data.normals, data.uvs, material=material,
                          triangle_materials=tri_mats, colors=data.colors, prototype=prototype)
        elif self.method == "geometry":
            from ..geometry import build_groove_geometry
            try:
                # Corner UVs: textures on the triangles are looked up where
                # the grooves method looks them up (docs/grooves.md).
                geo = build_groove_geometry(data, gdata, self.chordal_tolerance,
                                            keep_uvs=True, budget=self.budget)
            except FurrowError as e:
                e.prim = e.prim or str(prim.GetPath())
                raise
            self.geometry_info.append(geo.info)
            core.add_mesh(geo.points, geo.indices, geo.normals, geo.uvs, material=material,
                          triangle_materials=geo.triangle_materials, prototype=prototype)
        else:
            core.add_mesh(data.points, data.indices, data.normals, data.uvs, material=material,
                          triangle_materials=tri_mats, colors=data.colors,
                          groove_surface=add_groove_surface(core, gdata, str(prim.GetPath()),
                                                            data.uvs),
                          prototype=prototype)

    def _uv_primvar(self, prim, material: int) -> str:
        """groove:uvPrimvar on a grooved mesh, else the primvar its material's
        textures read, else st."""
        attr = prim.GetAttribute("groove:uvPrimvar")
        authored = attr.Get() if attr and attr.HasValue() else None
        return authored or self._materials.uv_primvars.get(material) or "st"


def _double_sided(mesh, time) -> bool:
    attr = mesh.GetDoubleSidedAttr()
    return not attr.HasAuthoredValue() or bool(attr.Get(time))
