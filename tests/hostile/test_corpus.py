"""The hostile-input corpus (issue 13): every case runs `furrow` in a child
process (kit.run: 2 GiB of memory) and must end with the documented exit
code, one error line naming what is wrong, no traceback, no signal death, no
output or temporary file left behind on failure, and peak memory under the
limit (kit.check). Stage cases break one thing of kit.base_stage; the
camera and light ones must also be reported by `furrow validate`'s rules.
"""
from __future__ import annotations

import concurrent.futures
import math
import os
import shutil
import subprocess
from dataclasses import dataclass, field
from typing import Callable, Optional

import pytest
from pxr import Gf, Sdf, UsdGeom, UsdLux, UsdShade, Vt

from furrow.validation import validate_file
from hostile import kit
from hostile.kit import base_stage, both, clear_xform, remove, set_attr, xform

NAN, INF = math.nan, math.inf
CAM, SUN, PLANE, SET, PROF, SETTINGS = ("/World/Cam", "/World/Sun", "/World/Plane",
                                        "/World/Grooves/Set", "/World/Grooves/Profile",
                                        "/Render/Settings")
IMAGES = ("o.exr", "o.png")


@dataclass
class Case:
    id: str
    rc: int
    fragments: tuple = ()
    edit: Optional[Callable] = None     # plants the defect into kit.base_stage
    flags: tuple = ()                   # added to `render STAGE -o out/o.exr -o out/o.png`
    argv: Optional[Callable] = None     # (tmp, stage, out) -> argv, instead of a render
    env: dict = field(default_factory=dict)
    rule: Optional[str] = None          # furrow validate reports it on the stage
    produced: tuple = IMAGES            # files a successful case adds to out/


def light(kind, path="/World/Lamp", **attrs):
    """An edit: define a UsdLux light of `kind` with attributes (name: value)."""
    def edit(stage):
        prim = getattr(UsdLux, kind).Define(stage, path).GetPrim()
        UsdGeom.XformCommonAPI(prim).SetTranslate(Gf.Vec3d(0, 0, 2))
        for name, value in attrs.items():
            prim.GetAttribute(name.replace("__", ":")).Set(value)
    return edit


def shaped_lamp(name, value):
    """An edit: a SphereLight with ShapingAPI's inputs:shaping:NAME = value."""
    def edit(stage):
        prim = UsdLux.SphereLight.Define(stage, "/World/Lamp").GetPrim()
        UsdGeom.XformCommonAPI(prim).SetTranslate(Gf.Vec3d(0, 0, 2))
        UsdLux.ShapingAPI.Apply(prim)
        prim.GetAttribute(f"inputs:shaping:{name}").Set(value)
    return edit


def surface_input(name, value, type_name):
    """An edit: the base material's UsdPreviewSurface input NAME = value."""
    return lambda stage: stage.GetPrimAtPath("/World/Mat/Surface").CreateAttribute(
        f"inputs:{name}", type_name).Set(value)


def gprim(kind, **attrs):
    """An edit: a UsdGeom gprim of `kind` above the plane with attributes set."""
    def edit(stage):
        prim = getattr(UsdGeom, kind).Define(stage, "/World/Shape").GetPrim()
        UsdGeom.XformCommonAPI(prim).SetTranslate(Gf.Vec3d(0, 0, 0.3))
        for name, value in attrs.items():
            prim.GetAttribute(name).Set(value)
    return edit


def instancer(**attrs):
    """An edit: a PointInstancer of two small spheres above the plane."""
    def edit(stage):
        pi = UsdGeom.PointInstancer.Define(stage, "/World/Instancer")
        ball = UsdGeom.Sphere.Define(stage, "/World/Instancer/Protos/Ball")
        ball.CreateRadiusAttr(0.05)
        pi.CreatePrototypesRel().SetTargets([ball.GetPath()])
        pi.CreateProtoIndicesAttr([0, 0])
        pi.CreatePositionsAttr([Gf.Vec3f(0, 0, 0.2), Gf.Vec3f(0.2, 0, 0.2)])
        for name, value in attrs.items():
            pi.GetPrim().GetAttribute(name).Set(value)
    return edit


def cage(**attrs):
    """An edit: a Catmull-Clark cube cage beside the grooved plane, with
    face-varying indexed st, and attributes set ('st_indices': st's indices)."""
    def edit(stage):
        mesh = UsdGeom.Mesh.Define(stage, "/World/Cage")
        mesh.CreatePointsAttr([Gf.Vec3f(x, y, z) for z in (0, 0.4)
                               for x, y in ((-.2, -.2), (.2, -.2), (.2, .2), (-.2, .2))])
        mesh.CreateFaceVertexCountsAttr([4] * 6)
        mesh.CreateFaceVertexIndicesAttr([0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5,
                                          2, 3, 7, 6, 3, 0, 4, 7])
        mesh.CreateSubdivisionSchemeAttr("catmullClark")
        st = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                                     UsdGeom.Tokens.faceVarying)
        st.Set([Gf.Vec2f(0, 0), Gf.Vec2f(1, 0), Gf.Vec2f(1, 1), Gf.Vec2f(0, 1)])
        st.SetIndices(Vt.IntArray(attrs.pop("st_indices", [0, 1, 2, 3] * 6)))
        for name, value in attrs.items():
            mesh.GetPrim().GetAttribute(name).Set(value)
    return edit


def texture_file(name, content):
    """An edit: the base material's diffuseColor from a UsdUVTexture reading
    `name`, a file of `content` written beside the stage."""
    def edit(stage):
        folder = os.path.dirname(stage.GetRootLayer().realPath)
        with open(os.path.join(folder, name), "wb") as f:
            f.write(content)
        tex = UsdShade.Shader.Define(stage, "/World/Mat/Tex")
        tex.CreateIdAttr("UsdUVTexture")
        tex.CreateInput("file", Sdf.ValueTypeNames.Asset).Set("./" + name)
        out = tex.CreateOutput("rgb", Sdf.ValueTypeNames.Float3)
        UsdShade.Shader(stage.GetPrimAtPath("/World/Mat/Surface")).CreateInput(
            "diffuseColor", Sdf.ValueTypeNames.Color3f).ConnectToSource(out)
    return edit


def settings_attr(name, value, type_name):
    return lambda stage: stage.GetPrimAtPath(SETTINGS).CreateAttribute(name, type_name).Set(value)


def foreign_type(path, name, type_name, value):
    """An edit: author attribute `name` with a type its schema does not declare."""
    def edit(stage):  # in the layer: the stage refuses a value of the wrong type
        spec = stage.GetRootLayer().GetPrimAtPath(path)
        if name in spec.properties:
            spec.RemoveProperty(spec.properties[name])
        Sdf.AttributeSpec(spec, name, type_name).default = value
    return edit


def render_flags(*flags):
    return lambda tmp, stage, out: ["render", stage, *flags]


def camera(name, value, fragment, **kw):
    return Case(f"camera-{name}-{value}", 1, ("scene.usda", f"{CAM}.{name}", fragment),
                edit=set_attr(CAM, name, value), rule="furrow:CameraValues", **kw)


def sun(name, value, fragment, **kw):
    return Case(f"light-{name.split(':')[-1]}-{value}", 1, ("scene.usda", f"{SUN}.{name}",
                                                            fragment),
                edit=set_attr(SUN, name, value), rule="furrow:LightValues", **kw)


def flag(flags, rc, *fragments, **kw):
    return Case("flag" + "".join(flags).replace("/", "_"), rc, fragments, flags=flags, **kw)


def author(args, rc, *fragments, **kw):
    def argv(tmp, stage, out):
        return ["author", args[0], stage, "-o", out / "grooves.usda", *args[1:]]
    return Case("author-" + "".join(args).replace("/", "_"), rc, fragments, argv=argv,
                produced=("grooves.usda",), **kw)


def double_scale(path, k):
    """An edit: a double-precision scale op of k on `path`."""
    def edit(stage):
        xf = UsdGeom.Xform.Define(stage, path) if path == "/World" else UsdGeom.Xformable(
            stage.GetPrimAtPath(path))
        xf.AddScaleOp(UsdGeom.XformOp.PrecisionDouble).Set(Gf.Vec3d(k, k, k))
    return edit


def nested_xforms(depth):
    """argv: a layer over the base stage with a second grooved plane under
    `depth` nested Xforms, each translating it a little (written as text:
    authoring 10^4 nested prim specs through Sdf takes minutes)."""
    def argv(tmp, stage, out):
        text = ['#usda 1.0\n(\n    subLayers = [@scene.usda@]\n)\n']
        for i in range(depth):
            text.append(f'def Xform "X{i}" {{\n    double3 xformOp:translate = (0, 0, 1e-5)\n'
                        '    uniform token[] xformOpOrder = ["xformOp:translate"]\n')
        text.append('def "Plane" (\n    references = </World/Plane>\n)\n{\n}\n')
        text.append("}\n" * depth)
        deep = tmp / "deep.usda"
        deep.write_text("".join(text))
        return ["render", deep, "-o", out / "o.exr", "-o", out / "o.png"]
    return argv


def text_stage(text, name="scene.usda"):
    def argv(tmp, stage, out):
        path = tmp / name
        path.write_text(text) if isinstance(text, str) else path.write_bytes(text)
        return ["render", path, "-o", out / "o.exr"]
    return argv


def cyclic_sublayers(tmp, stage, out):
    (tmp / "a.usda").write_text('#usda 1.0\n(\n    subLayers = [@b.usda@]\n)\n')
    (tmp / "b.usda").write_text('#usda 1.0\n(\n    subLayers = [@a.usda@]\n)\n')
    return ["render", tmp / "a.usda", "-o", out / "o.exr"]


def cyclic_reference(tmp, stage, out):
    (tmp / "r.usda").write_text('#usda 1.0\ndef Xform "W" (\n    references = </W>\n)\n{\n}\n')
    return ["render", tmp / "r.usda", "-o", out / "o.exr"]


def unicode_paths(tmp, stage, out):
    folder = out / "ünï cödé ✓"
    folder.mkdir()
    moved = tmp / "scène à rendre.usda"
    shutil.copy(stage, moved)
    return ["render", moved, "-o", folder / "ïmage 1.exr", "--stats", folder / "stäts.json"]


CASES = [
    # --- the cases of the issue ---------------------------------------------
    camera("focalLength", NAN, "is nan; allowed range (0, inf)"),
    camera("focalLength", INF, "is inf"),
    camera("horizontalAperture", NAN, "is nan"),
    camera("clippingRange", Gf.Vec2f(NAN, 100), "0 <= near < far"),
    camera("clippingRange", Gf.Vec2f(100, 1), "is (100, 1)"),
    Case("camera-transform-nan", 1, (CAM, "xformOp:transform", "nan"),
         edit=both(clear_xform(CAM), xform(CAM, "transform", Gf.Matrix4d(NAN))),
         rule="furrow:FiniteTransform"),
    Case("camera-transform-zero", 1, (CAM, "singular"),
         edit=both(clear_xform(CAM), xform(CAM, "transform", Gf.Matrix4d(0))),
         rule="furrow:CameraValues"),
    author(["parallel", "--count", "100000000"], 1, "100000000 paths", "FURROW_MAX_PATHS_PER_SET",
           "GB"),
    author(["parallel", "--count", "2000000"], 1, "2000000 paths", "limit of 1000000"),
    flag(("--seed", "-1"), 1, "--seed", "-1", "[0, 18446744073709551615]"),
    flag(("--seed", "99999999999999999999999"), 1, "--seed", "outside the allowed range"),
    flag(("--spp", "99999999999"), 1, "--spp", "99999999999", "[1, 65536]"),
    flag(("--res", "99999999999", "8"), 1, "--res", "[1, 65536]"),
    flag(("--res", "60000", "60000"), 1, "60000x60000 image buffers", "estimated", "GB",
         "memory limit"),
    Case("grid-100000-squared", 1, (PLANE, "groove:gridResolution", "100000"),
         edit=set_attr(PLANE, "groove:gridResolution", Gf.Vec2i(100000, 100000)),
         rule="furrow:GridResolution"),
    Case("light-intensity-nan", 1, (SUN, "inputs:intensity", "nan"),
         edit=set_attr(SUN, "inputs:intensity", NAN), rule="furrow:LightValues"),
    flag(("--frame", "nan"), 1, "--frame", "nan", "finite"),
    flag(("-o", "o.jpg"), 1, "o.jpg", "'.jpg'", ".exr or .png"),
    flag(("-o", "o.tif"), 1, "'.tif'"),
    flag(("--threads", "-1"), 1, "--threads", "[0, 4096]"),
    flag(("--camera", "/World/Nope"), 1, "/World/Nope: no prim at this path (--camera)"),
    Case("author-bounds-inverted", 1, ("bounds max (0, 0) must exceed bounds min (1, 1)",),
         argv=lambda tmp, stage, out: ["author", "parallel", stage, "-o", out / "g.usda",
                                       "--bounds", "1", "1", "0", "0"]),
    Case("stats-folder-missing", 2, ("missing/s.json", "output folder does not exist"),
         flags=("--stats", "missing/s.json")),
    # --- command-line numbers ----------------------------------------------
    flag(("--res", "0", "8"), 1, "--res", "0 is outside"),
    flag(("--res", "-5", "8"), 1, "--res"),
    flag(("--res", "8"), 1, "--res"),
    flag(("--res", "abc", "8"), 1, "invalid int value: 'abc'"),
    flag(("--res", "8.5", "8"), 1, "invalid int value: '8.5'"),
    flag(("--spp", "0"), 1, "--spp", "0 is outside"),
    flag(("--spp", "-3"), 1, "--spp"),
    flag(("--spp", "1e3"), 1, "--spp", "invalid int value"),
    flag(("--edge-spp", "0"), 1, "--edge-spp"),
    flag(("--edge-spp", "1000000"), 1, "--edge-spp"),
    flag(("--glossy-directions", "-1"), 1, "--glossy-directions", "-1 is outside"),
    flag(("--glossy-directions", "257"), 1, "--glossy-directions"),
    Case("settings-glossy-directions-huge", 1, ("groove:glossyDirections", "[0, 256]"),
         edit=set_attr(SETTINGS, "groove:glossyDirections", 100000),
         rule="furrow:GlossyDirections"),
    flag(("--threads", "100000"), 1, "--threads"),
    flag(("--frame", "inf"), 1, "--frame", "inf"),
    flag(("--frame", "-inf"), 1, "--frame"),
    flag(("--frame", "1e400"), 1, "--frame"),
    flag(("--frame", "soon"), 1, "--frame", "invalid float value"),
    flag(("--chordal-tolerance", "0", "--method", "geometry"), 1, "--chordal-tolerance",
         "[1e-07, inf)"),
    flag(("--chordal-tolerance", "1e-300", "--method", "geometry"), 1, "--chordal-tolerance"),
    Case("settings-chordal-tolerance-tiny", 1, ("groove:chordalTolerance", ">= 1e-07"),
         edit=set_attr(SETTINGS, "groove:chordalTolerance", 1e-300),
         flags=("--method", "geometry"), rule="furrow:ChordalTolerance"),
    flag(("--chordal-tolerance", "nan"), 1, "--chordal-tolerance"),
    flag(("--chordal-tolerance", "-1e-3"), 1, "--chordal-tolerance"),
    flag(("--method", "raster"), 1, "--method"),
    flag(("--effects", "masking=maybe"), 1, "--effects", "masking"),
    flag(("--effects", "glow=on"), 1, "--effects", "glow"),
    flag(("--seed", "0x10"), 1, "--seed", "invalid int value"),
    # --- outputs: checked before any work ------------------------------------
    flag(("-o", "noextension"), 1, "noextension", "unsupported file extension"),
    flag(("-o", "missing/o.exr"), 2, "missing/o.exr", "output folder does not exist"),
    flag(("-o", "."), 2, "is a folder"),
    flag(("-o", "o.exr"), 1, "is given twice"),
    flag(("--stats", "s.txt"), 1, "s.txt", "'.txt'", ".json"),
    flag(("--stats", "o.png"), 1, "'.png'", ".json"),
    # --- the stage file ---------------------------------------------------------
    Case("stage-missing", 2, ("nope.usda", "no such file"),
         argv=lambda tmp, stage, out: ["render", tmp / "nope.usda", "-o", out / "o.exr"]),
    Case("stage-is-a-folder", 2, ("not a file",),
         argv=lambda tmp, stage, out: ["render", tmp, "-o", out / "o.exr"]),
    Case("stage-garbage", 2, ("cannot be parsed",), argv=text_stage("#usda 1.0\ndef X {{{\n")),
    Case("stage-empty", 2, ("scene.usda",), argv=text_stage("")),
    Case("stage-binary-noise", 2, ("scene.usdc",), argv=text_stage(os.urandom(4096),
                                                                   "scene.usdc")),
    Case("stage-txt", 2, ("scene.txt",), argv=text_stage("hello", "scene.txt")),
    Case("stage-number-malformed", 2, ("cannot be parsed",), argv=text_stage(
        '#usda 1.0\ndef Camera "C" {\n    float focalLength = 1.2.3\n}\n')),
    Case("stage-number-huge", 1, ("focalLength", "inf"), argv=text_stage(
        '#usda 1.0\ndef Camera "C" {\n    float focalLength = 1e999\n}\n')),
    Case("cyclic-sublayers", 2, ("cannot be composed", "cycles"), argv=cyclic_sublayers),
    Case("cyclic-reference", 2, ("cannot be composed", "Cycle"), argv=cyclic_reference),
    # A missing layer is a warning (issue 11: studio assets often lack one),
    # a cycle an error.
    Case("missing-sublayer", 0, ("warning", "nope.usda"), argv=text_stage(
        '#usda 1.0\n(\n    subLayers = [@nope.usda@]\n)\n'), produced=("o.exr",)),
    # No camera: framed from the front as usdrecord does (issue 11), with a warning.
    Case("no-camera", 0, ("warning", "the stage has no camera: framing"),
         edit=both(remove(CAM), remove(SETTINGS))),
    flag(("--camera", "/World/Plane"), 1, "/World/Plane: is a Mesh, not a UsdGeomCamera"),
    flag(("--camera", "not a path"), 1, "no prim at this path"),
    Case("settings-camera-missing", 1, ("/World/Gone", "the render settings' camera"),
         edit=lambda stage: stage.GetPrimAtPath(SETTINGS).GetRelationship("camera")
         .SetTargets(["/World/Gone"])),
    # --- cameras --------------------------------------------------------------
    camera("focalLength", 0.0, "is 0"),
    camera("focalLength", -35.0, "is -35"),
    camera("verticalAperture", 0.0, "is 0"),
    camera("horizontalAperture", -1.0, "is -1"),
    camera("horizontalApertureOffset", INF, "is inf; allowed range (-inf, inf)"),
    camera("verticalApertureOffset", NAN, "is nan"),
    camera("clippingRange", Gf.Vec2f(1, INF), "is (1, inf)"),
    camera("clippingRange", Gf.Vec2f(-1, 10), "0 <= near < far"),
    camera("clippingRange", Gf.Vec2f(5, 5), "is (5, 5)"),
    camera("projection", "fisheye", "is 'fisheye'"),
    Case("camera-focalLength-nan-at-time-5", 1, (f"{CAM}.focalLength", "at time 5"),
         edit=set_attr(CAM, "focalLength", NAN, time=5), flags=("--frame", "5"),
         rule="furrow:CameraValues"),
    Case("camera-focalLength-string", 1, (CAM, "focalLength"),
         edit=foreign_type(CAM, "focalLength", Sdf.ValueTypeNames.String, "long"),
         rule="furrow:CameraValues"),
    Case("camera-parent-scale-0", 1, (CAM, "singular"),
         edit=lambda stage: UsdGeom.Xform.Define(stage, "/World").AddScaleOp().Set(
             Gf.Vec3f(0, 0, 0)), rule="furrow:CameraValues"),
    Case("camera-transform-overflow", 1, (CAM, "overflows"),
         edit=both(double_scale("/World", 1e200), double_scale(CAM, 1e200)),
         rule="furrow:CameraValues"),
    Case("camera-translate-inf", 1, (CAM, "xformOp:translate", "inf"),
         edit=xform(CAM, "translate", Gf.Vec3d(INF, 0, 0)), rule="furrow:FiniteTransform"),
    # --- lights -----------------------------------------------------------------
    sun("inputs:intensity", -1.0, "is -1; allowed range [0, inf)"),
    sun("inputs:intensity", INF, "is inf"),
    sun("inputs:exposure", NAN, "is nan"),
    sun("inputs:exposure", 1000.0, "is 1000; allowed range [-128, 128]"),
    sun("inputs:exposure", 128.0, "float range"),
    sun("inputs:color", Gf.Vec3f(NAN, 1, 1), "nan"),
    sun("inputs:color", Gf.Vec3f(1, -0.5, 1), "-0.5"),
    sun("inputs:angle", 720.0, "is 720; allowed range [0, 180]"),
    sun("inputs:angle", NAN, "is nan"),
    sun("inputs:diffuse", NAN, "is nan"),
    sun("inputs:specular", -1.0, "is -1"),
    Case("light-sphere-radius-negative", 1, ("/World/Lamp.inputs:radius", "is -1"),
         edit=light("SphereLight", inputs__radius=-1.0), rule="furrow:LightValues"),
    Case("light-sphere-radius-inf", 1, ("/World/Lamp.inputs:radius", "inf"),
         edit=light("SphereLight", inputs__radius=INF), rule="furrow:LightValues"),
    Case("light-sphere-intensity-nan", 1, ("/World/Lamp.inputs:intensity",),
         edit=light("SphereLight", inputs__intensity=NAN), rule="furrow:LightValues"),
    Case("light-transform-nan", 1, (SUN, "xformOp:transform"),
         edit=both(clear_xform(SUN), xform(SUN, "transform", Gf.Matrix4d(NAN))),
         rule="furrow:FiniteTransform"),
    Case("light-scale-0", 1, (SUN, "singular"),
         edit=xform(SUN, "scale", Gf.Vec3f(0, 0, 0)), rule="furrow:LightValues"),
    Case("light-intensity-string", 1, (SUN, "inputs:intensity"),
         edit=foreign_type(SUN, "inputs:intensity", Sdf.ValueTypeNames.String, "bright"),
         rule="furrow:LightValues"),
    # UsdGeomCamera's exposure scales every pixel: NaN or inf must not reach them
    camera("exposure", NAN, "is nan; allowed range [-128, 128]"),
    camera("exposure", 200.0, "allowed range [-128, 128]"),
    camera("exposure:iso", -5.0, "is -5"),
    camera("exposure:time", INF, "is inf"),
    camera("exposure:fStop", 0.0, "allowed range (0, inf)"),
    camera("exposure:responsivity", NAN, "is nan"),
    Case("camera-exposure-overflow", 1, (f"{CAM}.exposure", "linear exposure scale of inf"),
         edit=both(set_attr(CAM, "exposure:iso", 3e38), set_attr(CAM, "exposure:time", 3e38)),
         rule="furrow:CameraValues"),
    # every UsdLux light family, ShapingAPI and colorTemperature (a NaN one
    # crashed UsdLux's blackbody table lookup: signal 11)
    *[Case(f"light-{kind}-{name.split('__')[-1]}-{value}", 1,
           (f"/World/Lamp.{name.replace('__', ':')}", fragment),
           edit=light(kind, **{name: value}), rule="furrow:LightValues")
      for kind, name, value, fragment in [
          ("RectLight", "inputs__width", NAN, "is nan"),
          ("RectLight", "inputs__height", -1.0, "allowed range (0, inf)"),
          ("DiskLight", "inputs__radius", INF, "is inf"),
          ("CylinderLight", "inputs__length", NAN, "is nan"),
          ("CylinderLight", "inputs__radius", 0.0, "allowed range (0, inf)"),
          ("DomeLight", "inputs__intensity", NAN, "is nan"),
          ("SphereLight", "inputs__colorTemperature", NAN, "is nan"),
          ("SphereLight", "inputs__colorTemperature", -100.0, "allowed range [0, inf)")]],
    *[Case(f"light-shaping-{name}-{value}", 1, (f"/World/Lamp.inputs:shaping:{name}", fragment),
           edit=shaped_lamp(name, value), rule="furrow:LightValues")
      for name, value, fragment in [("cone:angle", NAN, "is nan"),
                                    ("cone:angle", -30.0, "allowed range [0, 180]"),
                                    ("cone:softness", INF, "is inf"),
                                    ("focus", NAN, "is nan")]],
    # materials: every UsdPreviewSurface input the core reads
    *[Case(f"material-{name}-{value}", 1, (f"/World/Mat/Surface.inputs:{name}", fragment),
           edit=surface_input(name, value, type_name), rule="furrow:PreviewSurfaceValues")
      for name, value, type_name, fragment in [
          ("opacityThreshold", NAN, Sdf.ValueTypeNames.Float, "nan"),
          ("useSpecularWorkflow", 7, Sdf.ValueTypeNames.Int, "[0, 1]"),
          ("normal", Gf.Vec3f(NAN, 0, 1), Sdf.ValueTypeNames.Normal3f, "nan")]],
    # render settings (and products, which share UsdRenderSettingsBase)
    *[Case(f"settings-{name}-{value}", 1, (f"{SETTINGS}.{name}", fragment),
           edit=settings_attr(name, value, type_name), rule="furrow:RenderSettingsValues")
      for name, value, type_name, fragment in [
          ("pixelAspectRatio", NAN, Sdf.ValueTypeNames.Float, "is nan"),
          ("pixelAspectRatio", 0.0, Sdf.ValueTypeNames.Float, "allowed range (0, inf)"),
          ("dataWindowNDC", Gf.Vec4f(NAN, 0, 1, 1), Sdf.ValueTypeNames.Float4, "nan"),
          ("dataWindowNDC", Gf.Vec4f(1, 1, 0, 0), Sdf.ValueTypeNames.Float4, "xmin < xmax"),
          ("aspectRatioConformPolicy", "nope", Sdf.ValueTypeNames.Token, "expandAperture")]],
    # depth of field and shutter
    camera("fStop", NAN, "is nan"),
    camera("fStop", -2.0, "allowed range [0, inf)"),
    camera("focusDistance", NAN, "is nan"),
    camera("shutter:open", NAN, "is nan"),
    # scenes that can only render black: exit 0, one warning line
    Case("camera-iso-0", 0, ("warning", "linear exposure scale is 0", "can only be black"),
         edit=set_attr(CAM, "exposure:iso", 0.0)),
    # The only light comes from below the plane: black only once rendered.
    Case("light-from-below", 0, ("warning", "every surface the camera sees rendered black"),
         edit=xform(SUN, "rotateX", 180.0)),
    Case("light-intensity-0", 0, ("warning", "zero emission", "can only be black"),
         edit=set_attr(SUN, "inputs:intensity", 0.0)),
    # No light at all: usdrecord's camera headlight (issue 11), with a warning.
    Case("no-lights", 0, ("warning", "the stage has no lights", "camera headlight"),
         edit=remove(SUN)),
    Case("light-exposure-tiny", 0, (), edit=set_attr(SUN, "inputs:exposure", -128.0)),
    # --- materials ----------------------------------------------------------
    Case("material-diffuse-nan", 1, ("/World/Mat/Surface.inputs:diffuseColor", "nan"),
         edit=set_attr("/World/Mat/Surface", "inputs:diffuseColor", Gf.Vec3f(NAN, 0.5, 0.5)),
         rule="furrow:PreviewSurfaceValues"),
    Case("material-roughness-2", 1, ("inputs:roughness", "[0, 1]"),
         edit=lambda stage: stage.GetPrimAtPath("/World/Mat/Surface").CreateAttribute(
             "inputs:roughness", Sdf.ValueTypeNames.Float).Set(2.0),
         rule="furrow:PreviewSurfaceValues"),
    Case("material-emissive-inf", 1, ("inputs:emissiveColor", "inf"),
         edit=lambda stage: stage.GetPrimAtPath("/World/Mat/Surface").CreateAttribute(
             "inputs:emissiveColor", Sdf.ValueTypeNames.Color3f).Set(Gf.Vec3f(INF, 0, 0)),
         rule="furrow:PreviewSurfaceValues"),
    # --- transforms, meshes, primvars ---------------------------------------
    Case("mesh-translate-nan", 1, (PLANE, "xformOp:translate", "nan"),
         edit=xform(PLANE, "translate", Gf.Vec3d(0, NAN, 0)), rule="furrow:FiniteTransform"),
    Case("mesh-scale-inf", 1, (PLANE, "xformOp:scale"),
         edit=xform(PLANE, "scale", Gf.Vec3f(INF, 1, 1)), rule="furrow:FiniteTransform"),
    Case("mesh-rotate-nan-at-time-2", 1, (PLANE, "xformOp:rotateXYZ", "at time 2"),
         edit=xform(PLANE, "rotateXYZ", Gf.Vec3f(NAN, 0, 0), time=2),
         rule="furrow:FiniteTransform"),
    Case("mesh-parent-translate-nan", 1, ("/World.xformOp:translate",),
         edit=lambda stage: UsdGeom.Xform.Define(stage, "/World").AddTranslateOp().Set(
             Gf.Vec3d(NAN, 0, 0)), rule="furrow:FiniteTransform"),
    Case("mesh-points-nan", 1, (PLANE, "points", "non-finite"),
         edit=set_attr(PLANE, "points", Vt.Vec3fArray([(NAN, 0, 0), (1, -1, 0), (1, 1, 0),
                                                      (-1, 1, 0)]))),
    Case("mesh-points-huge-under-scale", 1, (PLANE, "points", "float range"),
         edit=both(set_attr(PLANE, "points", Vt.Vec3fArray(
             [(-3e38, -1, 0), (3e38, -1, 0), (3e38, 1, 0), (-3e38, 1, 0)])),
             xform(PLANE, "scale", Gf.Vec3f(10, 1, 1)))),
    Case("mesh-indices-out-of-range", 1, (PLANE, "faceVertexIndices"),
         edit=set_attr(PLANE, "faceVertexIndices", Vt.IntArray([0, 1, 2, 99]))),
    Case("mesh-counts-mismatch", 1, (PLANE, "faceVertexCounts"),
         edit=set_attr(PLANE, "faceVertexCounts", Vt.IntArray([5]))),
    Case("mesh-counts-negative", 1, (PLANE, "faceVertexCounts"),
         edit=set_attr(PLANE, "faceVertexCounts", Vt.IntArray([-4, 8]))),
    Case("mesh-points-string", 1, (PLANE,),
         edit=foreign_type(PLANE, "points", Sdf.ValueTypeNames.String, "many")),
    Case("mesh-st-nan", 1, (PLANE, "primvars:st", "non-finite"),
         edit=set_attr(PLANE, "primvars:st", Vt.Vec2fArray([(NAN, 0), (1, 0), (1, 1),
                                                           (0, 1)]))),
    Case("mesh-st-too-few", 1, (PLANE, "primvars:st", "too few"),
         edit=set_attr(PLANE, "primvars:st", Vt.Vec2fArray([(0, 0)]))),
    Case("mesh-normals-nan", 1, (PLANE, "normals", "non-finite"),
         edit=set_attr(PLANE, "normals", Vt.Vec3fArray([(0, 0, NAN)] * 4))),
    Case("nested-xforms-10000", 0, (), argv=nested_xforms(10_000)),
    # --- render settings, groove data ----------------------------------------
    Case("settings-resolution-0", 1, (f"{SETTINGS}.resolution", "[1, 65536]"),
         edit=set_attr(SETTINGS, "resolution", Gf.Vec2i(0, 10)),
         rule="furrow:RenderSettingsResolution"),
    Case("settings-resolution-negative", 1, (f"{SETTINGS}.resolution",),
         edit=set_attr(SETTINGS, "resolution", Gf.Vec2i(-640, 480)),
         rule="furrow:RenderSettingsResolution"),
    Case("settings-resolution-over-memory", 1, ("65536x65536 image buffers",
                                                "the render settings' resolution", "GB"),
         edit=set_attr(SETTINGS, "resolution", Gf.Vec2i(65536, 65536))),
    Case("settings-maxOversampling-0", 1, (f"{SETTINGS}.groove:maxOversampling",),
         edit=set_attr(SETTINGS, "groove:maxOversampling", 0), rule="furrow:MaxOversampling"),
    Case("settings-oversamplingTolerance-nan", 1, ("groove:oversamplingTolerance",),
         edit=set_attr(SETTINGS, "groove:oversamplingTolerance", NAN),
         rule="furrow:OversamplingTolerance"),
    Case("grid-negative", 1, (PLANE, "groove:gridResolution", "-3"),
         edit=set_attr(PLANE, "groove:gridResolution", Gf.Vec2i(-3, 4)),
         rule="furrow:GridResolution"),
    Case("grid-over-memory", 1, (PLANE, "groove:gridResolution", "65536x65536 groove grid",
                                 "GB"),
         edit=set_attr(PLANE, "groove:gridResolution", Gf.Vec2i(65536, 65536))),
    Case("profile-points-nan", 1, (PROF, "points"),
         edit=set_attr(PROF, "points", Vt.Vec2fArray([(-0.01, 0), (NAN, -0.01), (0.01, 0)])),
         rule="furrow:FiniteValues"),
    Case("set-points-inf", 1, (SET, "points"),
         edit=set_attr(SET, "points", Vt.Vec2fArray([(0.5, INF)] + [(0.5, 0.5)] * 15)),
         rule="furrow:FiniteValues"),
    Case("set-scales-negative", 1, (SET, "scales"),
         edit=set_attr(SET, "scales", Vt.FloatArray([-1.0] * 16)), rule="furrow:Scales"),
    Case("set-counts-mismatch", 1, (SET, "curveVertexCounts"),
         edit=set_attr(SET, "curveVertexCounts", Vt.IntArray([2] * 9)),
         rule="furrow:CurveVertexCountsSum"),
    Case("set-profile-index-out-of-range", 1, (SET, "profileIndices"),
         edit=set_attr(SET, "profileIndices", Vt.IntArray([7])), rule="furrow:ProfileIndices"),
    # implicit gprims: sizes and axis
    *[Case(f"gprim-{kind}-{name}-{value}", 1, (f"/World/Shape.{name}", fragment),
           edit=gprim(kind, **{name: value}), rule="furrow:GprimValues")
      for kind, name, value, fragment in [
          ("Sphere", "radius", NAN, "is nan"), ("Sphere", "radius", -1.0, "[0, inf)"),
          ("Cube", "size", INF, "is inf"), ("Cylinder", "height", NAN, "is nan"),
          ("Cone", "radius", -0.2, "[0, inf)"), ("Cylinder", "axis", "W", "X, Y, Z")]],
    Case("gprim-cube-size-0", 0, (), edit=gprim("Cube", size=0.0)),
    # point instancers: indices, per-instance arrays, zero scales (hidden)
    *[Case(f"instancer-{name}-{label}", 1, (f"/World/Instancer.{name}", fragment),
           edit=instancer(**{name: value}), rule="furrow:PointInstancerValues")
      for name, label, value, fragment in [
          ("protoIndices", "out-of-range", [0, 5], "allowed: [0, 1)"),
          ("protoIndices", "negative", [-1, 0], "holds -1"),
          ("positions", "nan", [Gf.Vec3f(NAN, 0, 0), Gf.Vec3f(0, 0, 0)], "non-finite"),
          ("positions", "too-few", [Gf.Vec3f(0, 0, 0)], "1 entries for 2 protoIndices"),
          ("orientations", "nan", [Gf.Quath(NAN, 0, 0, 0), Gf.Quath(1, 0, 0, 0)],
           "non-finite"),
          ("scales", "nan", [Gf.Vec3f(NAN, 1, 1), Gf.Vec3f(1, 1, 1)], "non-finite"),
          ("velocities", "nan", [Gf.Vec3f(NAN, 0, 0), Gf.Vec3f(0, 0, 0)], "non-finite")]],
    # primvars the renderer reads, subdivision cages
    Case("mesh-displayColor-nan", 1, (f"{PLANE}.primvars:displayColor", "non-finite"),
         edit=lambda stage: UsdGeom.PrimvarsAPI(stage.GetPrimAtPath(PLANE)).CreatePrimvar(
             "displayColor", Sdf.ValueTypeNames.Color3fArray, UsdGeom.Tokens.vertex).Set(
             [Gf.Vec3f(NAN, 0, 0)] * 4), rule="furrow:MeshValues"),
    Case("mesh-st-index-out-of-range", 1, (f"{PLANE}.primvars:st:indices", "holds 99"),
         edit=lambda stage: UsdGeom.PrimvarsAPI(stage.GetPrimAtPath(PLANE)).GetPrimvar(
             "st").SetIndices(Vt.IntArray([0, 1, 2, 99])), rule="furrow:MeshValues"),
    *[Case(f"cage-{name}-{label}", 1, (f"/World/Cage.{name}", fragment),
           edit=cage(**attrs), rule="furrow:MeshValues")
      for name, label, attrs, fragment in [
          ("primvars:st:indices", "negative", {"st_indices": [0, 1, 2, -1] + [0, 1, 2, 3] * 5},
           "holds -1"),
          ("creaseSharpnesses", "nan", {"creaseIndices": [0, 1], "creaseLengths": [2],
                                        "creaseSharpnesses": [NAN]}, "holds nan"),
          ("creaseLengths", "too-long", {"creaseIndices": [0, 1], "creaseLengths": [5],
                                         "creaseSharpnesses": [1.0]}, "2 creaseIndices"),
          ("creaseIndices", "out-of-range", {"creaseIndices": [0, 99], "creaseLengths": [2],
                                             "creaseSharpnesses": [1.0]}, "[0, 8)"),
          ("cornerIndices", "out-of-range", {"cornerIndices": [99], "cornerSharpnesses": [2.0]},
           "holds 99"),
          ("cornerSharpnesses", "nan", {"cornerIndices": [1], "cornerSharpnesses": [NAN]},
           "holds nan"),
          ("holeIndices", "out-of-range", {"holeIndices": [50]}, "[0, 6)"),
          ("interpolateBoundary", "unknown", {"interpolateBoundary": "sideways"},
           "edgeAndCorner"),
          ("subdivisionScheme", "unknown", {"subdivisionScheme": "quadratic"}, "catmullClark")]],
    # textures OpenImageIO cannot read: a warning and the fallback
    Case("texture-garbage", 0, ("warning", "texture file './bad.png' cannot be read",
                                "fallback"), edit=texture_file("bad.png", b"\x89PNG garbage")),
    Case("texture-empty", 0, ("warning", "'./empty.exr' cannot be read"),
         edit=texture_file("empty.exr", b"")),
    # --- paths, environment, output folders, concurrency ------------------------
    Case("unicode-and-spaces", 0, (), argv=unicode_paths,
         produced=("ünï cödé ✓/ïmage 1.exr", "ünï cödé ✓/stäts.json")),
    Case("memory-limit-garbage", 1, ("FURROW_MAX_MEMORY", "not a positive size"),
         env={"FURROW_MAX_MEMORY": "lots"}),
    Case("memory-limit-1K", 1, ("8x8 image buffers", "memory limit of 1.0 KB",
                                "FURROW_MAX_MEMORY"), env={"FURROW_MAX_MEMORY": "1K"}),
    Case("limit-variable-garbage", 1, ("FURROW_MAX_PATH_VERTICES",),
         env={"FURROW_MAX_PATH_VERTICES": "1e3"}),
    # --- validate and author ----------------------------------------------------
    author(["parallel", "--count", "0"], 1, "--count", "[1, "),
    author(["parallel", "--count", "-5"], 1, "--count"),
    author(["parallel", "--angle", "inf"], 1, "--angle"),
    author(["parallel", "--width", "nan"], 1, "width must be finite"),
    author(["parallel", "--bounds", "nan", "0", "1", "1"], 1, "--bounds"),
    author(["parallel", "--grid", "100000", "5"], 1, "--grid", "[0, 65536]"),
    author(["tiles", "--nu", "100000", "--nv", "100000", "--brick-offset", "0.5"], 1,
           "paths", "limit"),
    author(["circles", "--count", "400000", "--segments", "100"], 1, "path vertices",
           "FURROW_MAX_PATH_VERTICES"),
    author(["circles", "--segments", "2"], 1, "--segments"),
    author(["scratches", "--seed", "-1"], 1, "--seed"),
    author(["scratches", "--bends", "3", "1"], 1, "bends"),
    author(["scratches", "--max-bend", "nan"], 1, "--max-bend"),
    author(["parallel", "--count", "5"], 0),
    author(["parallel", "--count", "200000"], 1, "memory limit of 1.0 MB",
           env={"FURROW_MAX_MEMORY": "1M"}),
]


def _build(case, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "previous.exr").write_bytes(b"previous")  # an earlier result: never touched
    stage = base_stage(tmp_path / "scene.usda", case.edit)
    if case.argv:
        argv = case.argv(tmp_path, stage, out)
    else:
        argv = ["render", stage, "-o", out / "o.exr", "-o", out / "o.png", *case.flags]
    return argv, out


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory):
    """Every case's (folder, out folder, listing before, Result): the stages
    are built here, the children run three at a time (each spends most of
    its second importing pxr and the core)."""
    prepared = {}
    for case in CASES:
        tmp = tmp_path_factory.mktemp("case")
        argv, out = _build(case, tmp)
        prepared[case.id] = (tmp, out, kit.listing(out), argv, case.env)
    with concurrent.futures.ThreadPoolExecutor(max_workers=3) as pool:
        futures = {cid: pool.submit(kit.run, argv, out, env)
                   for cid, (tmp, out, before, argv, env) in prepared.items()}
        return {cid: prepared[cid][:3] + (f.result(),) for cid, f in futures.items()}


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_hostile_case(case, outcomes):
    tmp, out, before, res = outcomes[case.id]
    kit.check(res, case.rc, case.fragments, out_dir=out, before=before,
              produced=case.produced if case.rc == 0 else ())
    if case.rule:  # furrow validate reports the same defect
        assert case.rule in {i.rule for i in validate_file(str(tmp / "scene.usda"))}


def test_ids_are_unique_and_the_corpus_is_large():
    ids = [c.id for c in CASES]
    assert len(ids) == len(set(ids))
    assert len(CASES) >= 80


def _mount_tmpfs(folder, options):
    """A small tmpfs at `folder`, or skip when this machine cannot mount."""
    folder.mkdir()
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("mounting a tmpfs needs root")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs: {r.stderr.strip()}")


@pytest.fixture
def small_folder(tmp_path):
    """A 16 KB tmpfs: too small for a 512x512 EXR."""
    folder = tmp_path / "small"
    _mount_tmpfs(folder, "size=16k")
    yield folder
    subprocess.run(["umount", str(folder)], check=True)


@pytest.fixture
def read_only_folder(tmp_path):
    """A read-only tmpfs (chmod does not stop root, a read-only mount does)."""
    folder = tmp_path / "ro"
    _mount_tmpfs(folder, "ro,size=64k")
    yield folder
    subprocess.run(["umount", str(folder)], check=True)


def test_full_output_folder(tmp_path, small_folder):
    stage = base_stage(tmp_path / "scene.usda")
    (small_folder / "previous.png").write_bytes(b"previous")
    before = kit.listing(small_folder)
    res = kit.run(["render", stage, "-o", small_folder / "o.exr", "-o", small_folder / "o.png",
                   "--res", "512", "512"], cwd=tmp_path)
    kit.check(res, 2, ["o.exr", "cannot be written"], out_dir=small_folder, before=before)


def test_read_only_output_folder_fails_before_rendering(tmp_path, read_only_folder):
    stage = base_stage(tmp_path / "scene.usda")
    res = kit.run(["render", stage, "-o", read_only_folder / "o.exr", "--res", "4096", "4096",
                   "--spp", "64"], cwd=tmp_path)
    kit.check(res, 2, ["o.exr", "cannot be written in its folder", "Read-only"],
              out_dir=read_only_folder, before={})
    assert res.seconds < 30  # a 4096x4096 64-spp render would take far longer


def test_author_to_read_only_folder(tmp_path, read_only_folder):
    stage = base_stage(tmp_path / "scene.usda")
    res = kit.run(["author", "parallel", stage, "-o", read_only_folder / "g.usda"],
                  cwd=tmp_path)
    kit.check(res, 2, ["g.usda: Read-only file system"], out_dir=read_only_folder, before={})


def test_concurrent_renders_to_one_output(tmp_path):
    """Four renders of different seeds to the same files: all succeed, the
    files are complete (one render's pair), no temporary is left."""
    stage = base_stage(tmp_path / "scene.usda")
    out = tmp_path / "out"
    out.mkdir()
    procs = [kit.start(["render", stage, "-o", out / "o.exr", "-o", out / "o.png",
                        "--stats", out / "s.json", "--res", "64", "64", "--seed", str(k),
                        "--method", "geometry", "--spp", "4"], cwd=out) for k in range(4)]
    for proc in procs:
        kit.check(kit.finish(proc), 0)
    assert sorted(os.listdir(out)) == ["o.exr", "o.png", "s.json"]
    assert (out / "o.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert oct((out / "s.json").stat().st_mode & 0o777) == oct(0o666 & ~_umask())


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_author_count_10_8_refuses_in_under_a_second(tmp_path):
    """The refusal itself (after the interpreter has started and imported
    pxr) is immediate; the whole child, interpreter start included, stays
    small."""
    import time
    from furrow import cli
    stage = base_stage(tmp_path / "scene.usda")
    t0 = time.perf_counter()
    rc = cli.main(["author", "parallel", str(stage), "-o", str(tmp_path / "g.usda"),
                   "--count", "100000000"])
    assert rc == 1 and time.perf_counter() - t0 < 1.0
    res = kit.run(["author", "parallel", stage, "-o", tmp_path / "g.usda",
                   "--count", "100000000"], cwd=tmp_path)
    kit.check(res, 1, ["47.7 GB"])
    assert res.peak_bytes < 400 << 20
    assert not (tmp_path / "g.usda").exists()


@pytest.mark.parametrize("count", [
    10 ** 5,
    pytest.param(10 ** 6, marks=pytest.mark.slow),
])
def test_many_prims(tmp_path, count):
    """`count` prims (authored as text, the fastest for USD to read) over the
    base stage: rendered within the memory limit. 10^6 prims peak at ~1.3-1.45
    GB resident, nearly all inside USD (its open alone: 1.27 GB, 8 s)."""
    stage = base_stage(tmp_path / "scene.usda")
    big = tmp_path / "many.usda"
    big.write_text('#usda 1.0\n(\n    subLayers = [@scene.usda@]\n)\ndef "Many" {\n'
                   + "".join(f'    def "P{i}" {{}}\n' for i in range(count)) + "}\n")
    out = tmp_path / "out"
    out.mkdir()
    res = kit.run(["render", big, "-o", out / "o.exr"], cwd=out, timeout=600)
    kit.check(res, 0, out_dir=out, before={}, produced=["o.exr"])


def test_zero_scale_instances_are_hidden_not_refused(tmp_path):
    """A PointInstancer instance scaled to 0 is culled, as pipelines use it:
    one of two instances is placed (--stats instances), exit 0."""
    import json
    stage = base_stage(tmp_path / "scene.usda",
                       edit=instancer(scales=[Gf.Vec3f(0, 0, 0), Gf.Vec3f(1, 1, 1)]))
    out = tmp_path / "out"
    out.mkdir()
    res = kit.run(["render", stage, "-o", out / "o.exr", "--stats", out / "s.json"], cwd=out)
    kit.check(res, 0, out_dir=out, before={}, produced=["o.exr", "s.json"])
    assert json.loads((out / "s.json").read_text())["instances"] == 1


@pytest.mark.parametrize("command", [["render"], ["validate"], ["author", "parallel"]])
def test_help_documents_exit_codes(command, capsys):
    from furrow import cli
    assert cli.main([*command, "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for code in ("0 ", "1 ", "2 ", "130", "143"):
        assert code in text, (command, code)


def test_stats_are_readable_like_the_images_and_reasons_read_well(tmp_path):
    """The --stats JSON gets the images' mode (it was 0600), and an effect's
    reason counts in good English ('1 surface has', was '1 surfaces have')."""
    import json
    stage = base_stage(tmp_path / "scene.usda")
    out = tmp_path / "out"
    out.mkdir()
    res = kit.run(["render", stage, "-o", out / "o.png", "--stats", out / "s.json"], cwd=out)
    kit.check(res, 0, out_dir=out, before={}, produced=["o.png", "s.json"])
    assert (out / "s.json").stat().st_mode == (out / "o.png").stat().st_mode
    stats = json.loads((out / "s.json").read_text())
    assert stats["effects"]["ends"]["reason"].startswith("1 surface has paths with ends")
    assert stats["warnings"] == [] and stats["memory_estimate_bytes"] > 0
