"""One traversal of a stage for everything that looks for prims of a kind.

The render reads the stage's render settings, materials (validation's
composition warnings), cameras, skeleton roots and the prims the scene
delegate walks. Each of those used to traverse the whole stage; with 10^6
prims every traversal costs seconds, nearly all of it in per-prim calls
into pxr (~1 us each). StageIndex makes one traversal (stage.Traverse():
active, loaded, defined, non-abstract prims outside instances, in
traversal order) with as few calls per prim as it can: the type name and
the applied API schemas, whose schema kinds are looked up once per pair
(IsA and HasAPI depend on them only), and for prims that are not Imageable
the instance flag (a typeless prim can be an instance or carry LightAPI).
Validation dispatches its rules by the same pairs (validation/dispatch.py).
"""
from pxr import Usd, UsdGeom, UsdRender, UsdShade


class StageIndex:
    """Prims of the stage's default traversal, each list in traversal order.

    scene: the prims the scene delegate's walk of the world acts on, a
        superset of them (the walk applies its own tests): Imageable prims,
        instances, and prims with applied API schemas.
    materials: Material prims. render_settings: RenderSettings prims.
    prims, schemas: every prim of the traversal and its (type name, applied
        API schemas), one shared tuple per distinct pair.
    """

    def __init__(self, stage: Usd.Stage):
        self.scene, self.materials, self.render_settings = [], [], []
        self.prims, self.schemas, self._scene_schemas = [], [], []
        self._of = {}  # schema -> scene_prims_of(schema)
        kinds = {}  # (type name, applied) -> (the pair, Imageable, Material, RenderSettings)
        instancing = bool(stage.GetPrototypes())  # else no prim is an instance
        for prim in stage.Traverse():
            pair = (prim.GetTypeName(), tuple(prim.GetAppliedSchemas()))
            kind = kinds.get(pair)
            if kind is None:
                kind = kinds[pair] = (pair, prim.IsA(UsdGeom.Imageable),
                                      prim.IsA(UsdShade.Material), prim.IsA(UsdRender.Settings))
            pair, imageable, material, settings = kind
            self.prims.append(prim)
            self.schemas.append(pair)
            if imageable or (instancing and prim.IsInstance()) or pair[1]:
                self.scene.append(prim)
                self._scene_schemas.append(pair)
            if material:
                self.materials.append(prim)
            elif settings:
                self.render_settings.append(prim)

    def scene_prims_of(self, schema) -> list:
        """The Imageable prims of a schema (cameras, skeleton roots); asked
        once per render product, hence kept. IsA is asked once per (type
        name, applied schemas) pair."""
        if schema not in self._of:
            is_a = {}
            for prim, pair in zip(self.scene, self._scene_schemas):
                if pair not in is_a:
                    is_a[pair] = prim.IsA(schema)
            self._of[schema] = [p for p, pair in zip(self.scene, self._scene_schemas)
                                if is_a[pair]]
        return self._of[schema]

    def walk_scene(self) -> "SceneWalk":
        return SceneWalk(self.scene)


class SceneWalk:
    """The scene prims as a Usd.PrimRange iterator would give them:
    PruneChildren() skips the descendants of the prim just given (the list
    is in traversal order, so they follow it)."""

    def __init__(self, prims: list):
        self._prims = prims
        self._last = self._pruned = None

    def __iter__(self):
        for prim in self._prims:
            if self._pruned is not None:
                if prim.GetPath().HasPrefix(self._pruned):
                    continue
                self._pruned = None  # past the pruned subtree
            self._last = prim
            yield prim

    def PruneChildren(self) -> None:  # noqa: N802 - Usd.PrimRange's name
        self._pruned = self._last.GetPath()
