"""One traversal of a stage for everything that looks for prims of a kind.

The render reads the stage's render settings, materials (validation's
composition warnings), cameras, skeleton roots and the prims the scene
delegate walks. Each of those used to traverse the whole stage; with 10^6
prims every traversal costs seconds, nearly all of it in per-prim calls
into pxr (~1 us each). StageIndex makes one traversal (stage.Traverse():
active, loaded, defined, non-abstract prims outside instances, in
traversal order) with as few calls per prim as it can: the type name,
whose schema kinds are looked up once per name (IsA depends on the type
name only), and for prims that are not Imageable the instance flag and
the applied API schemas (a typeless prim can be an instance or carry
LightAPI).
"""
from pxr import Usd, UsdGeom, UsdRender, UsdShade


class StageIndex:
    """Prims of the stage's default traversal, each list in traversal order.

    scene: the prims the scene delegate's walk of the world acts on, a
        superset of them (the walk applies its own tests): Imageable prims,
        instances, and prims with applied API schemas.
    materials: Material prims. render_settings: RenderSettings prims.
    """

    def __init__(self, stage: Usd.Stage):
        self.scene, self.materials, self.render_settings = [], [], []
        self._of = {}  # schema -> scene_prims_of(schema)
        kinds = {}  # type name -> (Imageable, Material, RenderSettings)
        instancing = bool(stage.GetPrototypes())  # else no prim is an instance
        for prim in stage.Traverse():
            name = prim.GetTypeName()
            kind = kinds.get(name)
            if kind is None:
                kind = kinds[name] = (prim.IsA(UsdGeom.Imageable), prim.IsA(UsdShade.Material),
                                      prim.IsA(UsdRender.Settings))
            imageable, material, settings = kind
            if imageable or (instancing and prim.IsInstance()) or prim.GetAppliedSchemas():
                self.scene.append(prim)
            if material:
                self.materials.append(prim)
            elif settings:
                self.render_settings.append(prim)

    def scene_prims_of(self, schema) -> list:
        """The Imageable prims of a schema (cameras, skeleton roots); asked
        once per render product, hence kept."""
        if schema not in self._of:
            self._of[schema] = [p for p in self.scene if p.IsA(schema)]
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
