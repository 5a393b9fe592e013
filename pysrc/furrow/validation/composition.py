"""Warnings about what a stage could not compose or shade, reported by
`furrow validate` next to the groove rules: layers, references and payloads
that do not resolve (USD's composition errors, naming the missing layer) and
materials whose surface is not a UsdPreviewSurface network (a MaterialX
file this USD build cannot open, say), which furrow renders grey. They are
warnings: the exit status stays about groove data.
"""
from pxr import Usd, UsdShade

from ..stage_index import StageIndex
from .report import Issue

UNRESOLVED = "furrow:UnresolvedAsset"
UNRESOLVED_FIX = "restore the file, or fix the asset path in the layer that names it"
MATERIAL = "furrow:UnsupportedMaterial"
MATERIAL_FIX = "add a UsdPreviewSurface network on the material's universal surface output"


def composition_warnings(stage: Usd.Stage, root: str, index: StageIndex) -> list[Issue]:
    """The warnings, materials found through the stage's index (outside
    instances: a material inside one is its prototype's, reported there)."""
    issues = []
    for error in stage.GetCompositionErrors():
        site = error.rootSite
        prim = str(site.path) if site and str(site.path) not in ("", "/") else None
        issues.append(Issue(root, prim, None, UNRESOLVED, "warning",
                            " ".join(str(error).split()), UNRESOLVED_FIX))
    for prim in index.materials:
        material = UsdShade.Material(prim)
        shader = material.ComputeSurfaceSource()[0]
        sid = shader.GetIdAttr().Get() if shader else None
        outputs = [o.GetBaseName() for o in material.GetOutputs() if o.HasConnectedSource()]
        if sid == "UsdPreviewSurface" or not (shader or outputs):
            continue  # a network furrow evaluates, or no network at all (the defaults)
        what = (f"its surface shader is {sid or shader.GetPrim().GetTypeName()}" if shader
                else f"no universal surface output (outputs: {', '.join(outputs)})")
        issues.append(Issue(root, str(prim.GetPath()), None, MATERIAL, "warning",
                            f"material renders as the default grey: {what}", MATERIAL_FIX))
    return issues
