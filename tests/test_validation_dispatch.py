"""The validation dispatch (validation/dispatch.py) and the transform screen
(scene_checks.surely_finite_transforms) against what they stand in for: the
(rule, prim) pairs a ValidationContext walking the stage hands furrow's
validators, and transform_findings asked prim by prim."""
import math

from hypothesis import given, settings, strategies as st
from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdShade, UsdValidation

from furrow.stage_index import StageIndex
from furrow.validation import RULES, RULES_BY_ID, register_validators, validate_stage
from furrow.validation.dispatch import Dispatch
from furrow.validation.registry import _check, stage_run
from furrow.validation.scene_checks import surely_finite_transforms


def context_pairs(stage) -> list:
    """(rule id, prim path) of every task call of a context given the stage."""
    context = UsdValidation.ValidationContext(register_validators())
    with stage_run() as run:
        context.Validate(stage)
    return sorted((rule.id, str(prim.GetPath())) for rule, prim in run.pending)


def dispatch_pairs(stage) -> list:
    dispatch = Dispatch(stage, StageIndex(stage), RULES)
    pairs = [(r.id, str(p.GetPath())) for p, rules in dispatch.world for r in rules]
    pairs += [(r.id, str(path)) for item in dispatch.proxied for r in item.rules
              for path in item.proxy_paths()]
    return sorted(pairs)


def nested_instances_stage() -> Usd.Stage:
    """Instances of a prototype holding an instance of another (and a
    light, a camera, a sphere, a material), that inner prototype also
    instanced directly; a class, an inactive prim, an over, a
    PointInstancer and a typeless prim with LightAPI beside them."""
    stage = Usd.Stage.CreateInMemory()
    stage.CreateClassPrim("/Assets")
    UsdGeom.Xform.Define(stage, "/Assets/Inner")
    UsdGeom.Mesh.Define(stage, "/Assets/Inner/Geom")
    UsdGeom.Xform.Define(stage, "/Assets/Outer")
    sub = UsdGeom.Xform.Define(stage, "/Assets/Outer/Sub").GetPrim()
    sub.GetReferences().AddInternalReference("/Assets/Inner")
    sub.SetInstanceable(True)
    UsdLux.SphereLight.Define(stage, "/Assets/Outer/Lamp")
    UsdGeom.Camera.Define(stage, "/Assets/Outer/Cam")
    UsdGeom.Sphere.Define(stage, "/Assets/Outer/Ball")
    material = UsdShade.Material.Define(stage, "/Assets/Outer/Looks/M")
    shader = UsdShade.Shader.Define(stage, "/Assets/Outer/Looks/M/S")
    shader.CreateIdAttr("UsdPreviewSurface")
    material.CreateSurfaceOutput().ConnectToSource(shader.ConnectableAPI(), "surface")
    for name, target in (("A0", "/Assets/Outer"), ("A1", "/Assets/Outer"),
                         ("B0", "/Assets/Inner")):
        prim = UsdGeom.Xform.Define(stage, f"/World/{name}").GetPrim()
        prim.GetReferences().AddInternalReference(target)
        prim.SetInstanceable(True)
    UsdGeom.Xform.Define(stage, "/World/Off")
    UsdGeom.Mesh.Define(stage, "/World/Off/Geom")
    stage.GetPrimAtPath("/World/Off").SetActive(False)
    stage.OverridePrim("/World/Over")
    UsdGeom.PointInstancer.Define(stage, "/World/Scatter")
    UsdLux.LightAPI.Apply(stage.DefinePrim("/World/Glow"))
    UsdGeom.Mesh.Define(stage, "/World/Plain")
    return stage


def test_dispatch_finds_the_pairs_a_context_walking_the_stage_gives():
    stage = nested_instances_stage()
    pairs = context_pairs(stage)
    assert ("furrow:MeshValues", "/World/A1/Sub/Geom") in pairs  # nested instance proxies
    assert ("furrow:LightValues", "/World/A0/Lamp") in pairs
    assert dispatch_pairs(stage) == pairs


def test_a_defect_in_a_nested_prototype_is_reported_on_every_proxy():
    stage = nested_instances_stage()
    stage.GetPrimAtPath("/Assets/Inner/Geom").GetAttribute("points").Set([(0, 0, math.nan)])
    issues = [(i.prim, i.property) for i in validate_stage(stage)
              if i.rule == "furrow:MeshValues"]
    assert issues == [(p, "points") for p in ("/World/A0/Sub/Geom", "/World/A1/Sub/Geom",
                                              "/World/B0/Geom")]


# --- the transform screen ----------------------------------------------------

VALUES = [0.0, 1.0, -2.5, 1e300, math.inf, -math.inf, math.nan]
OPS = ("translate", "scale", "rotateX", "rotateXYZ", "orient", "transform")


def add_op(xf, kind, value, inverse, sampled):
    """One xformOp of `kind` (all components `value`), with its inverse
    after it when `inverse`, at a time sample instead of the default when
    `sampled`."""
    suffix = f"s{len(xf.GetOrderedXformOps())}"
    op = {"translate": xf.AddTranslateOp, "scale": xf.AddScaleOp, "rotateX": xf.AddRotateXOp,
          "rotateXYZ": xf.AddRotateXYZOp, "orient": xf.AddOrientOp,
          "transform": xf.AddTransformOp}[kind](opSuffix=suffix)
    v = {"translate": Gf.Vec3d(value, 1, 2), "scale": Gf.Vec3f(value, 1, 1),
         "rotateX": value, "rotateXYZ": Gf.Vec3f(value, 0, 0),
         "orient": Gf.Quatf(1, value, 0, 0),
         "transform": Gf.Matrix4d(value, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1)}[kind]
    op.Set(v, Usd.TimeCode(1) if sampled else Usd.TimeCode.Default())
    if inverse:
        xf.AddXformOp(op.GetOpType(), op.GetPrecision(), suffix, isInverseOp=True)


op_spec = st.tuples(st.sampled_from(OPS), st.sampled_from(VALUES), st.booleans(),
                    st.booleans())


@settings(max_examples=80, deadline=None)
@given(stacks=st.lists(st.lists(op_spec, max_size=3), min_size=1, max_size=6))
def test_screened_transforms_have_no_findings(stacks):
    """The screen says 'certainly []' only where the rule finds nothing
    (transform_findings, an error in it a finding), whatever the ops, their
    values, inverses and samples; it says it for every prim of finite,
    unsampled ops with finite products."""
    stage = Usd.Stage.CreateInMemory()
    prims = []
    for k, stack in enumerate(stacks):
        xf = UsdGeom.Xform.Define(stage, f"/X{k}")
        for kind, value, inverse, sampled in stack:
            add_op(xf, kind, value, inverse, sampled)
        prims.append(xf.GetPrim())
    sure = surely_finite_transforms(prims)
    for prim, stack, screened in zip(prims, stacks, sure):
        findings = _check(RULES_BY_ID["furrow:FiniteTransform"], prim)
        if screened:
            assert findings == [], (stack, findings)
        plain = all(math.isfinite(v) and abs(v) < 1e100 and not sampled
                    for kind, v, _, sampled in stack)
        if plain:
            assert screened, stack


def test_the_screen_leaves_an_unreadable_transform_to_the_exact_check():
    stage = Usd.Stage.CreateInMemory()
    prim = UsdGeom.Xform.Define(stage, "/X").GetPrim()
    prim.CreateAttribute("xformOp:translate", Sdf.ValueTypeNames.String).Set("far")
    UsdGeom.Xformable(prim).GetXformOpOrderAttr().Set(["xformOp:translate"])
    assert not surely_finite_transforms([prim])[0]


def test_an_orient_op_is_checked_as_its_four_numbers():
    """A quaternion is read as (real, imaginary): finite passes (it used to
    be reported as 'cannot be checked'), a NaN component names the op."""
    stage = Usd.Stage.CreateInMemory()
    good = UsdGeom.Xform.Define(stage, "/Good")
    good.AddOrientOp().Set(Gf.Quatf(0.5, 0.5, 0.5, 0.5))
    bad = UsdGeom.Xform.Define(stage, "/Bad")
    bad.AddOrientOp().Set(Gf.Quatf(1, math.nan, 0, 0))
    issues = [(i.prim, i.property, i.message) for i in validate_stage(stage)
              if i.rule == "furrow:FiniteTransform"]
    assert issues == [("/Bad", "xformOp:orient", "is (1, nan, 0, 0); allowed: finite values")]
    assert list(surely_finite_transforms([good.GetPrim(), bad.GetPrim()])) == [True, False]
