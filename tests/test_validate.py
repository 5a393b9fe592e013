"""Tests of furrow's validation rules, their UsdValidation registration and
the `furrow validate` command.

Stages are built with plain pxr calls (and tests/stagekit.py). Each planted
defect is applied to a clean stage, written to a .usda file and checked
through the CLI: in process with furrow.cli_validate.main, and as the
`furrow` command (python -m furrow.cli) for exit codes and stderr.
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdShade, UsdValidation, Vt

import furrow
import stagekit
from furrow.cli_validate import main
from furrow.validation import RULES, RULES_BY_ID, register_validators, validate_stage
from furrow.validation.registry import plug_info_validators

PYSRC = pathlib.Path(furrow.__file__).resolve().parent.parent
NAN, INF = float("nan"), float("inf")

# --- building stages -------------------------------------------------------

# (type, wrap) -> curveVertexCounts of a clean set
PATH_KINDS = {
    ("linear", "nonperiodic"): [2, 3],
    ("linear", "periodic"): [3, 4],
    ("bezier", "nonperiodic"): [4, 7],
    ("bezier", "periodic"): [3, 6],
}


def set_attr(stage, path, name, value):
    """Set an attribute of /path; the attribute exists through the schema."""
    attr = stage.GetPrimAtPath(path).GetAttribute(name)
    assert attr, f"{path}.{name} is not defined by the schema"
    attr.Set(value)


def set_targets(stage, path, name, targets):
    stage.GetPrimAtPath(path).GetRelationship(name).SetTargets(
        [Sdf.Path(t) for t in targets])


def build_clean(type_="linear", wrap="nonperiodic") -> Usd.Stage:
    """A stage every furrow rule accepts: material, profile, set, surface
    and render settings."""
    stage = Usd.Stage.CreateInMemory()
    UsdShade.Material.Define(stage, "/Looks/Metal")
    stage.DefinePrim("/Profiles/V", "GrooveProfile")
    set_attr(stage, "/Profiles/V", "points",
             Vt.Vec2fArray([(-1, 0), (0, -1), (1, 0)]))
    set_targets(stage, "/Profiles/V", "materials", ["/Looks/Metal"])
    set_attr(stage, "/Profiles/V", "facetMaterialIndices", Vt.IntArray([0, -1]))

    counts = PATH_KINDS[(type_, wrap)]
    vertices = sum(counts)
    stage.DefinePrim("/Sets/S", "GrooveSet")
    set_attr(stage, "/Sets/S", "type", type_)
    set_attr(stage, "/Sets/S", "wrap", wrap)
    set_attr(stage, "/Sets/S", "curveVertexCounts", Vt.IntArray(counts))
    set_attr(stage, "/Sets/S", "points", Vt.Vec2fArray(
        [(0.1 * i, 0.05 * (i % 3)) for i in range(vertices)]))
    set_targets(stage, "/Sets/S", "profiles", ["/Profiles/V"])
    set_attr(stage, "/Sets/S", "profileIndices", Vt.IntArray([0] * len(counts)))
    set_attr(stage, "/Sets/S", "scales", Vt.FloatArray([1.0] * vertices))

    stagekit.plane(stage, "/Plane").GetPrim().ApplyAPI("GrooveSurfaceAPI")
    set_targets(stage, "/Plane", "groove:sets", ["/Sets/S"])

    stage.DefinePrim("/Render/Settings", "RenderSettings").ApplyAPI(
        "GrooveRenderSettingsAPI")
    set_attr(stage, "/Render/Settings", "groove:disabledEffects",
             ["indirect", "transmission"])
    return stage


def add_st(prim):
    """Author a texCoord2f[] primvars:st on prim."""
    UsdGeom.PrimvarsAPI(prim).CreatePrimvar(
        "st", Sdf.ValueTypeNames.TexCoord2fArray).Set(
        Vt.Vec2fArray([(0, 0), (1, 0), (1, 1), (0, 1)]))


def write(stage, tmp_path, name="scene.usda") -> str:
    path = str(tmp_path / name)
    stage.GetRootLayer().Export(path)
    return path


def run_cli(capfd, *argv):
    """main(argv) -> (exit status, stdout); asserts a clean stderr."""
    status = main(["validate", *argv])
    out, err = capfd.readouterr()
    assert "Traceback" not in err
    return status, out


def run_json(capfd, *paths):
    status, out = run_cli(capfd, "--format", "json", *paths)
    return status, json.loads(out)


# --- planted defects -------------------------------------------------------

@dataclass
class Defect:
    """A defect planted into build_clean(*kind) and the issue it must raise."""

    rule: str
    prim: str
    property: Optional[str]
    plant: Callable[[Usd.Stage], None]
    kind: tuple = ("linear", "nonperiodic")

    def __str__(self):
        return f"{self.rule}@{self.prim}.{self.property}"


def profile_points(points, indices=None):
    """Plant profile points (and matching facetMaterialIndices)."""
    def plant(stage):
        set_attr(stage, "/Profiles/V", "points", Vt.Vec2fArray(points))
        set_attr(stage, "/Profiles/V", "facetMaterialIndices", Vt.IntArray(
            indices if indices is not None else [-1] * (len(points) - 1)))
    return plant


def attr(path, name, value):
    return lambda stage: set_attr(stage, path, name, value)


def custom_attr(path, name, value, type_name):
    """Author a namespaced attribute no schema defines (furrow:pixelFilter)."""
    return lambda stage: stage.GetPrimAtPath(path).CreateAttribute(name, type_name).Set(value)


def targets(path, name, paths):
    return lambda stage: set_targets(stage, path, name, paths)


def apply_to_xform(api, with_st=False):
    def plant(stage):
        prim = stage.DefinePrim("/Other", "Xform")
        prim.ApplyAPI(api)
        if with_st:
            add_st(prim)
    return plant


def camera(name, value=None, transform=None):
    """Plant a camera with attribute `name` = value (and an xformOp:transform)."""
    def plant(stage):
        cam = UsdGeom.Camera.Define(stage, "/Cam")
        if name:
            cam.GetPrim().GetAttribute(name).Set(value)
        if transform is not None:
            cam.AddTransformOp().Set(transform)
    return plant


def light(kind, name, value, time=None):
    """Plant a UsdLux light of `kind` with attribute `name` = value (at `time`)."""
    def plant(stage):
        prim = getattr(UsdLux, kind).Define(stage, "/Light").GetPrim()
        attr = prim.GetAttribute(name)
        attr.Set(value) if time is None else attr.Set(value, time)
    return plant


def preview_input(name, type_name, value):
    """Plant a UsdPreviewSurface shader input on /Looks/Metal."""
    def plant(stage):
        shader = UsdShade.Shader.Define(stage, "/Looks/Metal/Surface")
        shader.CreateIdAttr("UsdPreviewSurface")
        shader.CreateInput(name, type_name).Set(value)
    return plant


def xform_op(value, time=None):
    def plant(stage):
        op = UsdGeom.Xform.Define(stage, "/Other").AddTranslateOp()
        op.Set(value) if time is None else op.Set(value, time)
    return plant


def array_set(**values):
    """Make /Sets/S a clean procedural array (one template path, 4 copies
    0.1 apart along u), then author `values` (attribute name -> value)."""
    def plant(stage):
        for name, value in (("curveVertexCounts", Vt.IntArray([2])),
                            ("points", Vt.Vec2fArray([(0, 0), (0, 1)])),
                            ("profileIndices", Vt.IntArray([0])),
                            ("scales", Vt.FloatArray([1, 1])),
                            ("groove:array:count", 4), ("groove:array:pitch", 0.1),
                            ("groove:array:direction", Gf.Vec2f(1, 0)),
                            *values.items()):
            set_attr(stage, "/Sets/S", name, value)
    return plant


def gprim(kind, name, value):
    """Plant a UsdGeom gprim of `kind` at /Shape with attribute `name` = value."""
    return lambda stage: getattr(UsdGeom, kind).Define(stage, "/Shape").GetPrim() \
        .GetAttribute(name).Set(value)


def instancer(**attrs):
    """Plant a PointInstancer of one sphere, two instances, with `attrs` set."""
    def plant(stage):
        pi = UsdGeom.PointInstancer.Define(stage, "/Instancer")
        proto = UsdGeom.Sphere.Define(stage, "/Instancer/Protos/Ball")
        pi.CreatePrototypesRel().SetTargets([proto.GetPath()])
        pi.CreateProtoIndicesAttr([0, 0])
        pi.CreatePositionsAttr([Gf.Vec3f(0, 0, 0), Gf.Vec3f(1, 0, 0)])
        for name, value in attrs.items():
            pi.GetPrim().GetAttribute(name).Set(value)
    return plant


P, S, M, R = "/Profiles/V", "/Sets/S", "/Plane", "/Render/Settings"
BEZIER, PERIODIC_BEZIER = ("bezier", "nonperiodic"), ("bezier", "periodic")

DEFECTS = [
    Defect("furrow:ProfilePointCount", P, "points", profile_points([(0, 0)])),
    Defect("furrow:ProfilePointCount", P, "points", profile_points([])),
    Defect("furrow:ProfileEndpointHeights", P, "points",
           profile_points([(-1, 0.5), (0, -1), (1, 0)])),
    Defect("furrow:ProfileEndpointHeights", P, "points",
           profile_points([(-1, 0), (0, -1), (1, -0.25)])),
    Defect("furrow:ProfileNonDecreasingB", P, "points",
           profile_points([(-1, 0), (1, -1), (0.5, 0)])),
    Defect("furrow:FiniteValues", P, "points",
           profile_points([(-1, 0), (NAN, -1), (1, 0)])),
    Defect("furrow:FiniteValues", S, "points",
           attr(S, "points", Vt.Vec2fArray([(0, 0), (1, INF), (0, 1), (1, 1), (2, 2)]))),
    Defect("furrow:FiniteValues", S, "scales",
           attr(S, "scales", Vt.FloatArray([1, 1, NAN, 1, 1]))),
    Defect("furrow:FacetMaterialIndices", P, "facetMaterialIndices",
           attr(P, "facetMaterialIndices", Vt.IntArray([0]))),
    Defect("furrow:FacetMaterialIndices", P, "facetMaterialIndices",
           attr(P, "facetMaterialIndices", Vt.IntArray([1, -2]))),
    Defect("furrow:ProfileMaterialTargets", P, "materials",
           targets(P, "materials", ["/Looks/Missing"])),
    Defect("furrow:ProfileMaterialTargets", P, "materials",
           targets(P, "materials", ["/Plane"])),
    Defect("furrow:CurveVertexCountsSum", S, "curveVertexCounts",
           attr(S, "curveVertexCounts", Vt.IntArray([2, 4]))),
    Defect("furrow:CurveVertexCountsPerPath", S, "curveVertexCounts",
           attr(S, "curveVertexCounts", Vt.IntArray([1, 4]))),
    Defect("furrow:CurveVertexCountsPerPath", S, "curveVertexCounts",
           attr(S, "curveVertexCounts", Vt.IntArray([5, 6])), BEZIER),
    Defect("furrow:CurveVertexCountsPerPath", S, "curveVertexCounts",
           attr(S, "curveVertexCounts", Vt.IntArray([4, 5])), PERIODIC_BEZIER),
    Defect("furrow:ProfileIndices", S, "profileIndices",
           attr(S, "profileIndices", Vt.IntArray([0, 0, 0]))),
    Defect("furrow:ProfileIndices", S, "profileIndices",
           attr(S, "profileIndices", Vt.IntArray([0, 1]))),
    Defect("furrow:ProfilesPresent", S, "profiles", targets(S, "profiles", [])),
    Defect("furrow:ProfileTargets", S, "profiles",
           targets(S, "profiles", ["/Looks/Metal"])),
    Defect("furrow:ProfileTargets", S, "profiles", targets(S, "profiles", ["/Nope"])),
    Defect("furrow:Scales", S, "scales", attr(S, "scales", Vt.FloatArray([1, 1, 1, 1]))),
    Defect("furrow:Scales", S, "scales",
           attr(S, "scales", Vt.FloatArray([1, 1, 1, 1, -0.5]))),
    Defect("furrow:ArrayCount", S, "groove:array:count", array_set(**{"groove:array:count": 0})),
    Defect("furrow:ArrayCount", S, "groove:array:count",
           array_set(**{"groove:array:count": 2_000_000})),
    Defect("furrow:ArrayTemplate", S, "curveVertexCounts",
           array_set(curveVertexCounts=Vt.IntArray([2, 2]),
                     points=Vt.Vec2fArray([(0, 0), (0, 1), (1, 0), (1, 1)]),
                     scales=Vt.FloatArray([1] * 4), profileIndices=Vt.IntArray([0, 0]))),
    Defect("furrow:ArrayPlacement", S, "groove:array:pitch",
           array_set(**{"groove:array:pitch": 0.0})),
    Defect("furrow:ArrayPlacement", S, "groove:array:pitch",
           array_set(**{"groove:array:pitch": INF})),
    Defect("furrow:ArrayPlacement", S, "groove:array:direction",
           array_set(**{"groove:array:direction": Gf.Vec2f(0, 0)})),
    Defect("furrow:ArrayPlacement", S, "groove:array:direction",
           array_set(**{"groove:array:direction": Gf.Vec2f(NAN, 1)})),
    Defect("furrow:ArrayPlacement", S, "groove:array:phase",
           array_set(**{"groove:array:phase": NAN})),
    Defect("furrow:ArrayPerCopy", S, "groove:array:scales",
           array_set(**{"groove:array:scales": Vt.FloatArray([1, 1, 1])})),
    Defect("furrow:ArrayPerCopy", S, "groove:array:scales",
           array_set(**{"groove:array:scales": Vt.FloatArray([1, 1, -1, 1])})),
    Defect("furrow:ArrayPerCopy", S, "groove:array:profileIndices",
           array_set(**{"groove:array:profileIndices": Vt.IntArray([0, 0])})),
    Defect("furrow:ArrayPerCopy", S, "groove:array:profileIndices",
           array_set(**{"groove:array:profileIndices": Vt.IntArray([0, 1, 0, 0])})),
    Defect("furrow:FiniteValues", S, "groove:array:scales",
           array_set(**{"groove:array:scales": Vt.FloatArray([1, NAN, 1, 1])})),
    Defect("furrow:AllowedTokens", S, "type", attr(S, "type", "cubic")),
    Defect("furrow:AllowedTokens", S, "wrap", attr(S, "wrap", "closed")),
    Defect("furrow:AllowedTokens", M, "groove:uvWrap", attr(M, "groove:uvWrap", "mirror")),
    Defect("furrow:SurfaceOnMesh", "/Other", None,
           apply_to_xform("GrooveSurfaceAPI", with_st=True)),
    Defect("furrow:SurfaceUvPrimvar", M, "groove:uvPrimvar",
           attr(M, "groove:uvPrimvar", "uv")),
    Defect("furrow:SurfaceSetTargets", M, "groove:sets",
           targets(M, "groove:sets", ["/Profiles/V"])),
    Defect("furrow:SurfaceSetTargets", M, "groove:sets",
           targets(M, "groove:sets", ["/Sets/Gone"])),
    Defect("furrow:RenderSettingsOnRenderSettings", "/Other", None,
           apply_to_xform("GrooveRenderSettingsAPI")),
    Defect("furrow:DisabledEffects", R, "groove:disabledEffects",
           attr(R, "groove:disabledEffects", ["masking", "glow"])),
    Defect("furrow:OversamplingTolerance", R, "groove:oversamplingTolerance",
           attr(R, "groove:oversamplingTolerance", 0.0)),
    Defect("furrow:OversamplingTolerance", R, "groove:oversamplingTolerance",
           attr(R, "groove:oversamplingTolerance", NAN)),
    Defect("furrow:MaxOversampling", R, "groove:maxOversampling",
           attr(R, "groove:maxOversampling", 0)),
    Defect("furrow:MaxDepth", R, "groove:maxDepth", attr(R, "groove:maxDepth", 65)),
    Defect("furrow:MaxDepth", R, "groove:maxDepth", attr(R, "groove:maxDepth", -1)),
    Defect("furrow:GlossyDirections", R, "groove:glossyDirections",
           attr(R, "groove:glossyDirections", 257)),
    Defect("furrow:GlossyDirections", R, "groove:glossyDirections",
           attr(R, "groove:glossyDirections", -1)),
    Defect("furrow:ChordalTolerance", R, "groove:chordalTolerance",
           attr(R, "groove:chordalTolerance", -0.001)),
    Defect("furrow:GridResolution", M, "groove:gridResolution",
           attr(M, "groove:gridResolution", Gf.Vec2i(100000, 100000))),
    Defect("furrow:GridResolution", M, "groove:gridResolution",
           attr(M, "groove:gridResolution", Gf.Vec2i(-1, 4))),
    Defect("furrow:RenderSettingsResolution", R, "resolution",
           attr(R, "resolution", Gf.Vec2i(0, 10))),
    Defect("furrow:RenderSettingsValues", R, "pixelAspectRatio",
           attr(R, "pixelAspectRatio", NAN)),
    Defect("furrow:RenderSettingsValues", R, "dataWindowNDC",
           attr(R, "dataWindowNDC", Gf.Vec4f(0.5, 0, 0.5, 1))),
    Defect("furrow:RenderSettingsValues", R, "aspectRatioConformPolicy",
           attr(R, "aspectRatioConformPolicy", "stretch")),
    Defect("furrow:RenderSettingsPixelFilter", R, "furrow:pixelFilter",
           custom_attr(R, "furrow:pixelFilter", "sinc", Sdf.ValueTypeNames.Token)),
    Defect("furrow:RenderSettingsPixelFilter", R, "furrow:pixelFilterWidth",
           custom_attr(R, "furrow:pixelFilterWidth", NAN, Sdf.ValueTypeNames.Float)),
    Defect("furrow:RenderSettingsSection5Footprint", R, "furrow:section5Footprint",
           custom_attr(R, "furrow:section5Footprint", "rhombus", Sdf.ValueTypeNames.Token)),
    Defect("furrow:CameraValues", "/Cam", "exposure:fStop", camera("exposure:fStop", 0.0)),
    Defect("furrow:CameraValues", "/Cam", "exposure", camera("exposure", NAN)),
    Defect("furrow:CameraValues", "/Cam", "focusDistance", camera("focusDistance", -1.0)),
    Defect("furrow:CameraValues", "/Cam", "focalLength", camera("focalLength", NAN)),
    Defect("furrow:CameraValues", "/Cam", "focalLength", camera("focalLength", INF)),
    Defect("furrow:CameraValues", "/Cam", "horizontalAperture",
           camera("horizontalAperture", 0.0)),
    Defect("furrow:CameraValues", "/Cam", "verticalApertureOffset",
           camera("verticalApertureOffset", NAN)),
    Defect("furrow:CameraValues", "/Cam", "clippingRange",
           camera("clippingRange", Gf.Vec2f(100, 1))),
    Defect("furrow:CameraValues", "/Cam", "clippingRange",
           camera("clippingRange", Gf.Vec2f(NAN, 1))),
    Defect("furrow:CameraValues", "/Cam", None, camera(None, transform=Gf.Matrix4d(0))),
    Defect("furrow:LightValues", "/Light", "inputs:intensity",
           light("DistantLight", "inputs:intensity", NAN)),
    Defect("furrow:LightValues", "/Light", "inputs:intensity",
           light("SphereLight", "inputs:intensity", -1.0, time=3)),
    Defect("furrow:LightValues", "/Light", "inputs:exposure",
           light("DistantLight", "inputs:exposure", INF)),
    Defect("furrow:LightValues", "/Light", "inputs:exposure",
           light("DistantLight", "inputs:exposure", 127.0)),
    Defect("furrow:LightValues", "/Light", "inputs:color",
           light("SphereLight", "inputs:color", Gf.Vec3f(1, -1, 1))),
    Defect("furrow:LightValues", "/Light", "inputs:angle",
           light("DistantLight", "inputs:angle", 400.0)),
    Defect("furrow:LightValues", "/Light", "inputs:radius",
           light("SphereLight", "inputs:radius", NAN)),
    Defect("furrow:LightValues", "/Light", "inputs:width",
           light("RectLight", "inputs:width", 0.0)),
    Defect("furrow:LightValues", "/Light", "inputs:colorTemperature",
           light("DomeLight", "inputs:colorTemperature", NAN)),
    Defect("furrow:PreviewSurfaceValues", "/Looks/Metal/Surface", "inputs:opacityThreshold",
           preview_input("opacityThreshold", Sdf.ValueTypeNames.Float, 2.0)),
    Defect("furrow:PreviewSurfaceValues", "/Looks/Metal/Surface", "inputs:roughness",
           preview_input("roughness", Sdf.ValueTypeNames.Float, 1.5)),
    Defect("furrow:PreviewSurfaceValues", "/Looks/Metal/Surface", "inputs:diffuseColor",
           preview_input("diffuseColor", Sdf.ValueTypeNames.Color3f, Gf.Vec3f(NAN, 0, 0))),
    Defect("furrow:MeshValues", M, "faceVertexIndices", attr(M, "faceVertexIndices",
                                                             Vt.IntArray([0, 1, 2, 99]))),
    Defect("furrow:MeshValues", M, "points", attr(M, "points", Vt.Vec3fArray(
        [Gf.Vec3f(NAN, 0, 0), Gf.Vec3f(1, 0, 0), Gf.Vec3f(1, 1, 0), Gf.Vec3f(0, 1, 0)]))),
    Defect("furrow:MeshValues", M, "subdivisionScheme", attr(M, "subdivisionScheme", "nurbs")),
    Defect("furrow:GprimValues", "/Shape", "radius", gprim("Sphere", "radius", NAN)),
    Defect("furrow:GprimValues", "/Shape", "axis", gprim("Cylinder", "axis", "W")),
    Defect("furrow:PointInstancerValues", "/Instancer", "protoIndices",
           instancer(protoIndices=[0, 3])),
    Defect("furrow:PointInstancerValues", "/Instancer", "scales",
           instancer(scales=[Gf.Vec3f(1, 1, 1)])),
    Defect("furrow:FiniteTransform", "/Other", "xformOp:translate",
           xform_op(Gf.Vec3d(0, NAN, 0))),
    Defect("furrow:FiniteTransform", "/Other", "xformOp:translate",
           xform_op(Gf.Vec3d(INF, 0, 0), time=2)),
]


def test_every_rule_has_a_planted_defect():
    assert {d.rule for d in DEFECTS} == set(RULES_BY_ID)


@pytest.mark.parametrize("defect", DEFECTS, ids=str)
def test_planted_defect_is_reported_by_its_rule_only(defect, tmp_path, capfd):
    stage = build_clean(*defect.kind)
    defect.plant(stage)
    path = write(stage, tmp_path)

    status, issues = run_json(capfd, path)

    assert status == 1
    assert {i["rule"] for i in issues} == {defect.rule}
    issue = issues[0]
    assert (issue["file"], issue["prim"], issue["property"]) == (
        path, defect.prim, defect.property)
    assert issue["severity"] == "error"
    assert issue["message"] and issue["fix"] == RULES_BY_ID[defect.rule].fix


def test_text_line_names_file_prim_property_rule_and_fix(tmp_path, capfd):
    stage = build_clean()
    profile_points([(-1, 0.5), (0, -1), (1, 0)])(stage)
    path = write(stage, tmp_path)

    status, out = run_cli(capfd, path)

    line, summary = out.strip().splitlines()
    assert status == 1
    assert line == (f"{path}:/Profiles/V.points: error "
                    "[furrow:ProfileEndpointHeights] points[0].w = 0.5; the end "
                    "heights must be 0 (fix: set w of the first and last point to 0)")
    assert summary == "1 error in 1 file"


def test_prim_level_issue_has_no_property(tmp_path, capfd):
    stage = build_clean()
    apply_to_xform("GrooveRenderSettingsAPI")(stage)

    status, out = run_cli(capfd, write(stage, tmp_path))

    assert status == 1
    assert ":/Other: error [furrow:RenderSettingsOnRenderSettings]" in out


def test_file_is_the_layer_that_authored_the_defect(tmp_path, capfd):
    weak = Sdf.Layer.CreateNew(str(tmp_path / "weak.usda"))
    weak_stage = Usd.Stage.Open(weak)
    weak_stage.OverridePrim("/Profiles/V").CreateAttribute(
        "points", Sdf.ValueTypeNames.Float2Array).Set(
        Vt.Vec2fArray([(-1, 0), (0, -1), (1, 0.5)]))
    weak.Save()
    stage = build_clean()
    stage.GetPrimAtPath("/Profiles/V").GetAttribute("points").Clear()
    stage.GetRootLayer().subLayerPaths.append("weak.usda")
    root = write(stage, tmp_path)

    status, issues = run_json(capfd, root)

    assert status == 1
    assert [(i["rule"], i["file"]) for i in issues] == [
        ("furrow:ProfileEndpointHeights", weak.realPath)]


def test_all_findings_of_one_prim_are_reported(tmp_path, capfd):
    stage = build_clean()
    set_attr(stage, S, "scales", Vt.FloatArray([-1, 1, 1]))  # length and sign
    set_targets(stage, S, "profiles", ["/Looks/Metal", "/Nope"])

    status, issues = run_json(capfd, write(stage, tmp_path))

    assert status == 1
    assert sorted((i["rule"], i["message"]) for i in issues) == [
        ("furrow:ProfileTargets", "target </Looks/Metal> is a Material, not a GrooveProfile"),
        ("furrow:ProfileTargets", "target </Nope> does not exist"),
        ("furrow:Scales", "has 3 entries but points has 5"),
        ("furrow:Scales", "negative at scales[0] = -1"),
    ]


def test_attribute_of_a_foreign_type_is_reported_not_raised(tmp_path, capfd):
    text = '#usda 1.0\ndef GrooveProfile "P"\n{\n    string points = "oops"\n}\n'
    path = tmp_path / "foreign.usda"
    path.write_text(text)

    status, issues = run_json(capfd, str(path))

    assert status == 1
    assert issues and all(i["prim"] == "/P" for i in issues)
    assert any("cannot be checked" in i["message"] for i in issues)


# --- clean stages ----------------------------------------------------------

@pytest.mark.parametrize("kind", PATH_KINDS, ids="-".join)
def test_clean_stage_exits_0(kind, tmp_path, capfd):
    status, out = run_cli(capfd, write(build_clean(*kind), tmp_path))
    assert (status, out) == (0, "no errors in 1 file\n")


def test_clean_array_set_exits_0(tmp_path, capfd):
    stage = build_clean()
    array_set(**{"groove:array:phase": 0.05,
                 "groove:array:scales": Vt.FloatArray([1, 0.5, 2, 0]),
                 "groove:array:profileIndices": Vt.IntArray([0] * 4)})(stage)
    assert run_cli(capfd, write(stage, tmp_path))[0] == 0


def test_array_count_is_bounded_by_the_memory_limit(tmp_path, capfd, monkeypatch):
    """A count within the path limits but whose per-copy storage exceeds
    FURROW_MAX_MEMORY is reported by furrow:ArrayCount with the estimate."""
    monkeypatch.setenv("FURROW_MAX_MEMORY", "1M")
    stage = build_clean()
    array_set(**{"groove:array:count": 100_000})(stage)
    status, issues = run_json(capfd, write(stage, tmp_path))
    assert status == 1 and [i["rule"] for i in issues] == ["furrow:ArrayCount"]
    assert "memory limit" in issues[0]["message"]


def test_clean_defaults_exit_0(tmp_path, capfd):
    """Empty arrays and fallback values are valid."""
    stage = Usd.Stage.CreateInMemory()
    stage.DefinePrim("/S", "GrooveSet")
    stage.DefinePrim("/R", "RenderSettings").ApplyAPI("GrooveRenderSettingsAPI")
    assert run_cli(capfd, write(stage, tmp_path))[0] == 0


def test_json_output_parses_with_the_documented_keys(tmp_path, capfd):
    stage = build_clean()
    attr(R, "groove:maxOversampling", 0)(stage)
    status, issues = run_json(capfd, write(stage, tmp_path))
    assert status == 1
    assert set(issues[0]) == {"file", "prim", "property", "rule", "severity",
                              "message", "fix"}


# --- files that cannot be read --------------------------------------------

UNREADABLE_FILES = {
    "missing": None,
    "directory": "dir",
    "empty": b"",
    "garbage": bytes(range(256)) * 4,
    "unparsable": b'#usda 1.0\ndef GrooveProfile "P" {\n  float2[] points = [(1, 2)\n',
    "unknown-format": b"hello\n",
}


def make_unreadable(tmp_path, kind) -> str:
    content = UNREADABLE_FILES[kind]
    path = tmp_path / ("scene.txt" if kind == "unknown-format" else "scene.usda")
    if content == "dir":
        path.mkdir()
    elif content is not None:
        path.write_bytes(content)
    return str(path)


def run_subprocess(*argv):
    env = dict(os.environ, PYTHONPATH=str(PYSRC))
    return subprocess.run([sys.executable, "-m", "furrow.cli", *argv],
                          capture_output=True, text=True, env=env, timeout=120)


@pytest.mark.parametrize("kind", UNREADABLE_FILES)
def test_unreadable_file_exits_2_without_traceback(kind, tmp_path):
    path = make_unreadable(tmp_path, kind)

    result = run_subprocess("validate", path)

    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert result.stdout.startswith(f"{path}: error [furrow:FileUnreadable] ")


def test_unreadable_file_wins_over_errors_and_all_files_are_reported(tmp_path, capfd):
    bad = build_clean()
    attr(R, "groove:maxOversampling", 0)(bad)
    paths = [write(bad, tmp_path, "bad.usda"), str(tmp_path / "missing.usda"),
             write(build_clean(), tmp_path, "good.usda")]

    status, issues = run_json(capfd, *paths)

    assert status == 2
    assert sorted(i["rule"] for i in issues) == [
        "furrow:FileUnreadable", "furrow:MaxOversampling"]


def test_usage_error_exits_1_without_traceback():
    # A missing FILE argument is invalid input (exit 1); 2 is for unreadable files.
    result = run_subprocess("validate")
    assert result.returncode == 1
    assert "Traceback" not in result.stderr


# --- UsdValidation registration --------------------------------------------

def test_validators_are_registered_with_usd_validation():
    registry = UsdValidation.ValidationRegistry()
    names = {v.GetMetadata().name for v in registry.GetOrLoadAllValidators()}
    assert {rule.id for rule in RULES} <= names
    for rule in RULES:
        meta = registry.GetOrLoadValidatorByName(rule.id).GetMetadata()
        assert rule.id.startswith("furrow:")
        assert list(meta.GetKeywords()) == ["furrow"]
        assert list(meta.GetSchemaTypes()) == rule.type_names()
        assert meta.doc == rule.doc


def test_registration_is_idempotent():
    first = register_validators()
    assert register_validators() == first
    assert len(first) == len(RULES)


def test_rules_compose_with_a_usd_validation_context():
    """USD's own keyword context runs furrow's validators."""
    stage = build_clean()
    attr(R, "groove:chordalTolerance", 0.0)(stage)
    context = UsdValidation.ValidationContext(keywords=["furrow"],
                                              includeAllAncestors=False)
    errors = context.Validate(stage)
    assert [e.GetIdentifier() for e in errors] == ["furrow:ChordalTolerance.OutOfRange"]
    assert errors[0].GetSites()[0].GetProperty().GetName() == "groove:chordalTolerance"


def test_validator_ignores_prims_of_other_schemas():
    stage = build_clean()
    validator = UsdValidation.ValidationRegistry().GetOrLoadValidatorByName(
        "furrow:ProfilePointCount")
    assert validator.Validate(stage.GetPrimAtPath("/Plane")) == []
    assert validator.Validate(stage.GetPseudoRoot()) == []


PLUGIN_PATH_CHECK = """
import json, pathlib, shutil, sys
from pxr import Plug
plugin = pathlib.Path(sys.argv[1])
Plug.Registry().RegisterPlugins([str(plugin)])  # before furrow and the registry
import furrow.validation
from pxr import Usd, UsdValidation
registry = UsdValidation.ValidationRegistry()
meta = registry.GetOrLoadValidatorByName("furrow:ProfilePointCount").GetMetadata()
assert meta.plugin and meta.plugin.name == "furrow", meta.plugin
stage = Usd.Stage.CreateInMemory()
stage.DefinePrim("/P", "GrooveProfile")
print([i.rule for i in furrow.validation.validate_stage(stage)])
"""


def test_validators_declared_in_plug_info_register_by_name(tmp_path):
    """With plug_info_validators() under "Validators" in plugInfo.json the
    metadata comes from the plugin (RegisterPluginPrimValidator)."""
    plugin = tmp_path / "plugin"
    shutil.copytree(furrow.PLUGIN_DIR, plugin)
    info_path = plugin / "plugInfo.json"
    info = json.loads("\n".join(line for line in info_path.read_text().splitlines()
                                if not line.startswith("#")))
    info["Plugins"][0]["Info"]["Validators"] = plug_info_validators()
    info_path.write_text(json.dumps(info))
    env = dict(os.environ, PYTHONPATH=str(PYSRC))

    result = subprocess.run([sys.executable, "-c", PLUGIN_PATH_CHECK, str(plugin)],
                            capture_output=True, text=True, env=env, timeout=120)

    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "['furrow:ProfilePointCount']"


# --- rule properties -------------------------------------------------------

def in_memory_prim(schema, **values):
    """(stage, prim): a /X prim of `schema`; keep the stage to keep the prim."""
    stage = Usd.Stage.CreateInMemory()
    prim = stage.DefinePrim("/X", schema)
    for name, value in values.items():
        prim.GetAttribute(name).Set(value)
    return stage, prim


def expected_count_ok(count, type_, wrap):
    if type_ == "linear":
        return count >= 2
    n, remainder = divmod(count - (wrap == "nonperiodic"), 3)
    return n >= 1 and remainder == 0


@settings(max_examples=60, deadline=None)
@given(counts=st.lists(st.integers(-2, 14), max_size=6),
       kind=st.sampled_from(sorted(PATH_KINDS)))
def test_per_path_counts_match_the_definition(counts, kind):
    _stage, prim = in_memory_prim("GrooveSet", type=kind[0], wrap=kind[1],
                          curveVertexCounts=Vt.IntArray(counts))
    reported = bool(RULES_BY_ID["furrow:CurveVertexCountsPerPath"].check(prim))
    assert reported == (not all(expected_count_ok(c, *kind) for c in counts))


finite = st.floats(-10, 10, allow_nan=False, width=32)


@settings(max_examples=60, deadline=None)
@given(bs=st.lists(finite, min_size=2, max_size=8),
       ws=st.lists(finite, min_size=8, max_size=8))
def test_well_formed_profiles_pass_every_profile_rule(bs, ws):
    bs = sorted(bs)
    ws = [0.0] + ws[1:len(bs) - 1] + [0.0]
    _stage, prim = in_memory_prim("GrooveProfile",
                          points=Vt.Vec2fArray(list(zip(bs, ws))))
    for rule in RULES:
        if "GrooveProfile" in rule.schemas:
            assert rule.check(prim) == [], rule.id


# --- performance -----------------------------------------------------------

def test_million_vertices_validate_in_under_2_seconds():
    paths, per_path = 250_000, 4
    vertices = paths * per_path
    stage = build_clean()
    set_attr(stage, S, "curveVertexCounts", Vt.IntArray.FromNumpy(
        np.full(paths, per_path, dtype=np.int32)))
    set_attr(stage, S, "points", Vt.Vec2fArray.FromNumpy(
        np.random.default_rng(0).random((vertices, 2), dtype=np.float32)))
    set_attr(stage, S, "scales", Vt.FloatArray.FromNumpy(
        np.ones(vertices, dtype=np.float32)))
    set_attr(stage, S, "profileIndices", Vt.IntArray.FromNumpy(
        np.zeros(paths, dtype=np.int32)))
    start = time.perf_counter()
    issues = validate_stage(stage)
    elapsed = time.perf_counter() - start

    print(f"validated {vertices} path vertices in {elapsed:.3f} s")
    assert issues == []
    assert elapsed < 2.0
