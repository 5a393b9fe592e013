"""furrow's validation rules: pure checks of one prim, returning findings.

Each Rule names the schema it applies to and a check(prim) -> [Finding].
Checks read values at the default time, never raise on well-typed data and
leave NaN/inf to furrow:FiniteValues, so that each defect is reported by
exactly one rule. registry.py turns every rule into a UsdValidation
validator named rule.id ("furrow:" + rule.name).
"""
import functools
import math
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
from pxr import Tf, Usd, UsdGeom

from ..contract import MAX_GLOSSY_DIRECTIONS, MIN_CHORDAL_TOLERANCE, SECTION5_ATTR
from ..delegate.render_settings_adapter import EFFECTS
from ..pixel_filter import FILTER_ATTR, WIDTH_ATTR
from .checks import (array_length, bad_targets, index_range, name_entries,
                     non_finite, plural, read_array, show, target_count)
from .finding import Finding
from . import array_rules, scene_checks

PREFIX = "furrow:"


@functools.cache
def _type(schema: str) -> Tf.Type:
    """The TfType of a schema identifier such as "GrooveProfile" (looked
    up once: applies_to runs for every prim a rule checks)."""
    return Usd.SchemaRegistry.GetTypeFromName(schema)


@functools.cache
def _is_api(schema: str) -> bool:
    return Usd.SchemaRegistry().IsAppliedAPISchema(_type(schema))


@dataclass(frozen=True)
class Rule:
    """One validation rule; registered as one UsdValidation validator.

    schemas: identifiers of the schemas (typed or applied API) whose prims
        the rule checks. error: the UsdValidation error name of its findings.
    doc: what the rule requires. fix: one-line repair, shown per finding.
    per_prototype: see registry.StageRun. screen: a test of many prims at
    once, True where check(prim) is certainly [] (validate_stage checks
    the others one by one).
    """

    name: str
    schemas: tuple[str, ...]
    error: str
    doc: str
    fix: str
    check: Callable[[Usd.Prim], list[Finding]]
    # The findings depend on the prim's own values only (not its path, its
    # targets or its ancestors): equal on every instance proxy of a prim.
    per_prototype: bool = False
    screen: Optional[Callable[[list], np.ndarray]] = None

    @property
    def id(self) -> str:
        """Validator name and rule id, e.g. "furrow:ProfilePointCount"."""
        return PREFIX + self.name

    def type_names(self) -> list[str]:
        """TfType names of the schemas, as UsdValidation schemaTypes wants."""
        return [_type(schema).typeName for schema in self.schemas]

    def applies_to(self, prim: Usd.Prim) -> bool:
        """True when prim is of (or has applied) one of the rule's schemas."""
        return any(prim.HasAPI(_type(s)) if _is_api(s) else prim.IsA(_type(s))
                   for s in self.schemas)


# --- GrooveProfile ---------------------------------------------------------

def _profile_points(prim: Usd.Prim) -> np.ndarray:
    return read_array(prim, "points", np.float64, width=2)


def check_point_count(prim: Usd.Prim) -> list[Finding]:
    """A profile needs at least 2 points."""
    count = len(_profile_points(prim))
    if count >= 2:
        return []
    return [Finding("points", f"has {plural(count, 'point')}; a profile needs at least 2")]


def check_endpoint_heights(prim: Usd.Prim) -> list[Finding]:
    """The first and last points lie on the surface (w = 0)."""
    points = _profile_points(prim)
    if not len(points):
        return []
    ends = np.unique([0, len(points) - 1])
    heights = points[ends, 1]
    bad = np.isfinite(heights) & (heights != 0)
    if not bad.any():
        return []
    values = ", ".join(f"points[{i}].w = {show(w)}"
                       for i, w in zip(ends[bad], heights[bad]))
    return [Finding("points", f"{values}; the end heights must be 0")]


def check_non_decreasing_b(prim: Usd.Prim) -> list[Finding]:
    """b never decreases from one profile point to the next."""
    points = _profile_points(prim)
    decreasing = np.concatenate(([False], np.diff(points[:, 0]) < 0))
    if not decreasing.any():
        return []
    return [Finding("points", "b decreases at "
                              + name_entries(points, decreasing, "points"))]


_FLOAT_ARRAYS = (("points", 2), ("scales", 1), (array_rules.SCALES, 1))


def check_finite(prim: Usd.Prim) -> list[Finding]:
    """Float arrays (points, scales, groove:array:scales) hold no NaN or infinity."""
    return [finding for name, width in _FLOAT_ARRAYS if prim.HasAttribute(name)
            for finding in non_finite(prim, name, width)]


def check_facet_material_indices(prim: Usd.Prim) -> list[Finding]:
    """One index per facet, each -1 or an index into materials."""
    name = "facetMaterialIndices"
    indices = read_array(prim, name, np.int64)
    if not len(indices):
        return []
    facets = max(len(_profile_points(prim)) - 1, 0)
    findings = [] if len(indices) == facets else [Finding(
        name, f"has {plural(len(indices), 'entry', 'entries')} but the "
              f"profile has {plural(facets, 'facet')} (len(points) - 1)")]
    materials = target_count(prim, "materials")
    return findings + index_range(name, indices, -1, materials, "materials")


def check_material_targets(prim: Usd.Prim) -> list[Finding]:
    """Every materials target is an existing UsdShade Material."""
    return bad_targets(prim, "materials", _type("Material"))


# --- GrooveSet -------------------------------------------------------------

def _vertex_counts(prim: Usd.Prim) -> np.ndarray:
    return read_array(prim, "curveVertexCounts", np.int64)


def check_counts_sum(prim: Usd.Prim) -> list[Finding]:
    """curveVertexCounts sums to the number of points."""
    total = int(_vertex_counts(prim).sum())
    points = array_length(prim, "points")
    if total == points:
        return []
    return [Finding("curveVertexCounts",
                    f"sums to {total} but points has "
                    + plural(points, "entry", "entries"))]


# (type, wrap) -> (minimum count, step, offset, requirement): a valid count
# is >= minimum with (count - offset) % step == 0.
_PATH_SHAPES = {
    ("linear", "nonperiodic"): (2, 1, 0, "at least 2"),
    ("linear", "periodic"): (2, 1, 0, "at least 2"),
    ("bezier", "nonperiodic"): (4, 3, 1, "3n+1 (n >= 1)"),
    ("bezier", "periodic"): (3, 3, 0, "3n (n >= 1)"),
}


def check_counts_per_path(prim: Usd.Prim) -> list[Finding]:
    """Each path has a vertex count its type and wrap allow."""
    kind = (prim.GetAttribute("type").Get(), prim.GetAttribute("wrap").Get())
    if kind not in _PATH_SHAPES:
        return []  # unknown tokens: furrow:AllowedTokens reports them
    minimum, step, offset, requirement = _PATH_SHAPES[kind]
    counts = _vertex_counts(prim)
    bad = (counts < minimum) | ((counts - offset) % step != 0)
    if not bad.any():
        return []
    return [Finding("curveVertexCounts",
                    f"{name_entries(counts, bad, 'curveVertexCounts')}: a {kind[1]} "
                    f"{kind[0]} path needs {requirement} vertices")]


def check_profile_indices(prim: Usd.Prim) -> list[Finding]:
    """No, one, or one-per-path profile indices, each into profiles."""
    name = "profileIndices"
    indices = read_array(prim, name, np.int64)
    paths = array_length(prim, "curveVertexCounts")
    findings = [] if len(indices) in (0, 1, paths) else [Finding(
        name, f"has {plural(len(indices), 'entry', 'entries')}; expected 0, 1 "
              f"or one per path ({paths})")]
    profiles = target_count(prim, "profiles")
    if profiles:  # without targets furrow:ProfilesPresent reports the set
        findings += index_range(name, indices, 0, profiles, "profiles")
    return findings


def check_profiles_present(prim: Usd.Prim) -> list[Finding]:
    """A set with paths targets at least one profile."""
    paths = array_length(prim, "curveVertexCounts")
    if not paths or target_count(prim, "profiles"):
        return []
    return [Finding("profiles", f"has no targets but the set has {plural(paths, 'path')}")]


def check_profile_targets(prim: Usd.Prim) -> list[Finding]:
    """Every profiles target is an existing GrooveProfile."""
    return bad_targets(prim, "profiles", _type("GrooveProfile"))


def check_scales(prim: Usd.Prim) -> list[Finding]:
    """No scales, or one scale >= 0 per path vertex."""
    scales = read_array(prim, "scales", np.float64)
    if not len(scales):
        return []
    vertices = array_length(prim, "points")
    findings = [] if len(scales) == vertices else [Finding(
        "scales", f"has {plural(len(scales), 'entry', 'entries')} but points "
                  f"has {vertices}")]
    negative = np.isfinite(scales) & (scales < 0)
    if negative.any():
        findings.append(Finding(
            "scales", "negative at " + name_entries(scales, negative, "scales")))
    return findings


# --- tokens ----------------------------------------------------------------

_TOKEN_ATTRS = ("type", "wrap", "groove:uvWrap", "groove:footprintFilter")


def check_allowed_tokens(prim: Usd.Prim) -> list[Finding]:
    """type, wrap, groove:uvWrap and groove:footprintFilter hold one of their
    schema's allowedTokens."""
    findings = []
    for attr in filter(None, map(prim.GetAttribute, _TOKEN_ATTRS)):
        allowed = list(attr.GetMetadata("allowedTokens") or [])
        value = attr.Get()
        if value not in allowed:
            findings.append(Finding(attr.GetName(), f"is '{value}'; allowed: "
                                                    + ", ".join(allowed)))
    return findings


def check_disabled_effects(prim: Usd.Prim) -> list[Finding]:
    """groove:disabledEffects names only known effects."""
    name = "groove:disabledEffects"
    unknown = [e for e in prim.GetAttribute(name).Get() or [] if e not in EFFECTS]
    if not unknown:
        return []
    return [Finding(name, "unknown: " + ", ".join(map(repr, unknown)))]


# --- GrooveSurfaceAPI, GrooveRenderSettingsAPI -----------------------------

def applied_to(api: str, schema: str) -> Callable[[Usd.Prim], list[Finding]]:
    """A check that the prim carrying `api` is a `schema` prim."""
    tf_type = _type(schema)

    def check(prim: Usd.Prim) -> list[Finding]:
        if prim.IsA(tf_type):
            return []
        kind = prim.GetTypeName() or "untyped prim"
        return [Finding(None, f"{api} is applied to a {kind}; it needs a {schema}")]
    return check


def check_uv_primvar(prim: Usd.Prim) -> list[Finding]:
    """The primvar named by groove:uvPrimvar is authored on the prim."""
    name = prim.GetAttribute("groove:uvPrimvar").Get() or ""
    primvar = UsdGeom.PrimvarsAPI(prim).GetPrimvar(name)
    if primvar and primvar.HasAuthoredValue():
        return []
    return [Finding("groove:uvPrimvar", f"names '{name}' but primvars:{name} "
                                        "is not authored on this prim")]


def check_set_targets(prim: Usd.Prim) -> list[Finding]:
    """Every groove:sets target is an existing GrooveSet."""
    return bad_targets(prim, "groove:sets", _type("GrooveSet"))


def lower_bound(name: str, bound: float,
                strict: bool) -> Callable[[Usd.Prim], list[Finding]]:
    """A check that attribute `name` is finite and > bound (>= if not strict)."""
    relation = ">" if strict else ">="

    def check(prim: Usd.Prim) -> list[Finding]:
        value = prim.GetAttribute(name).Get()
        if value is not None and math.isfinite(value) and (
                value > bound if strict else value >= bound):
            return []
        return [Finding(name, f"is {show(value)}; it must be {relation} {bound:g}")]
    return check


def int_range(name: str, lo: int, hi: int) -> Callable[[Usd.Prim], list[Finding]]:
    """A check that integer attribute `name` lies in [lo, hi]."""
    def check(prim: Usd.Prim) -> list[Finding]:
        value = prim.GetAttribute(name).Get()
        if value is None or lo <= value <= hi:
            return []
        return [Finding(name, f"is {show(value)}; it must be in [{lo}, {hi}]")]
    return check


def at_stage_times(check, attrs=()) -> Callable[[Usd.Prim], list[Finding]]:
    """A scene check (scene_checks.py) at the default time and every authored
    time sample of `attrs` and of the prim's xformOps."""
    return lambda prim: check(prim, scene_checks.stage_times(prim, attrs))


PROFILE, SET = ("GrooveProfile",), ("GrooveSet",)
SURFACE, RENDER = ("GrooveSurfaceAPI",), ("GrooveRenderSettingsAPI",)

RULES = (
    Rule("ProfilePointCount", PROFILE, "TooFewPoints",
         "A GrooveProfile has at least 2 points.",
         "give the profile at least 2 (b, w) points", check_point_count),
    Rule("ProfileEndpointHeights", PROFILE, "EndpointOffSurface",
         "A GrooveProfile starts and ends on the surface: "
         "points[0].w = points[-1].w = 0.",
         "set w of the first and last point to 0", check_endpoint_heights),
    Rule("ProfileNonDecreasingB", PROFILE, "DecreasingB",
         "The b coordinates of a GrooveProfile's points never decrease.",
         "reorder or move the points so b never decreases",
         check_non_decreasing_b),
    Rule("FiniteValues", PROFILE + SET, "NonFiniteValue",
         "points and scales hold no NaN or infinite values.",
         "replace NaN and infinite entries with finite numbers", check_finite),
    Rule("FacetMaterialIndices", PROFILE, "BadFacetMaterialIndex",
         "facetMaterialIndices is empty or has one entry per facet "
         "(len(points) - 1), each -1 or an index into materials.",
         "author one index per facet, each -1 or < the number of materials",
         check_facet_material_indices),
    Rule("ProfileMaterialTargets", PROFILE, "BadMaterialTarget",
         "Every materials target of a GrooveProfile is a UsdShade Material.",
         "make every materials target an existing Material prim",
         check_material_targets),
    Rule("CurveVertexCountsSum", SET, "VertexCountMismatch",
         "The curveVertexCounts of a GrooveSet sum to len(points).",
         "make curveVertexCounts sum to the number of points",
         check_counts_sum),
    Rule("CurveVertexCountsPerPath", SET, "BadPathVertexCount",
         "Each GrooveSet path has at least 2 vertices (linear), or 3n+1 "
         "(bezier, nonperiodic) or 3n (bezier, periodic) with n >= 1.",
         "use >= 2 vertices per linear path, 3n+1 (nonperiodic) or 3n "
         "(periodic) per bezier path", check_counts_per_path),
    Rule("ProfileIndices", SET, "BadProfileIndex",
         "profileIndices is empty, one value, or one value per path, each an "
         "index into profiles.",
         "author 0, 1 or one index per path, each < the number of profiles",
         check_profile_indices),
    Rule("ProfilesPresent", SET, "NoProfiles",
         "A GrooveSet with paths targets at least one GrooveProfile.",
         "add a GrooveProfile target to profiles", check_profiles_present),
    Rule("ProfileTargets", SET, "BadProfileTarget",
         "Every profiles target of a GrooveSet is a GrooveProfile.",
         "make every profiles target an existing GrooveProfile prim",
         check_profile_targets),
    Rule("Scales", SET, "BadScale",
         "scales is empty or has one value >= 0 per path vertex.",
         "author one scale >= 0 per point, or no scales", check_scales),
    Rule("ArrayCount", SET, "OutOfRange",
         "An authored groove:array:count is >= 1, and its copies are within "
         "FURROW_MAX_PATHS_PER_SET, FURROW_MAX_PATH_VERTICES and the memory limit.",
         "set groove:array:count >= 1 within the limits (see the message), or unauthor it "
         "for explicit paths", array_rules.check_count),
    Rule("ArrayTemplate", SET, "BadArrayTemplate",
         "A GrooveSet with groove:array:count holds exactly one (template) path.",
         "author exactly one path in curveVertexCounts and points",
         array_rules.check_template),
    Rule("ArrayPlacement", SET, "OutOfRange",
         "An array's groove:array:pitch is finite and > 0, groove:array:direction finite and "
         "non-zero, groove:array:phase finite.",
         "author a finite pitch > 0, a finite non-zero direction and a finite phase",
         array_rules.check_placement),
    Rule("ArrayPerCopy", SET, "BadPerCopyValue",
         "groove:array:scales and groove:array:profileIndices are empty or hold one entry "
         "per copy; scales >= 0, indices into profiles.",
         "author groove:array:count entries (scales >= 0, indices < the number of "
         "profiles), or none", array_rules.check_per_copy),
    Rule("AllowedTokens", SET + SURFACE + RENDER, "DisallowedToken",
         "type, wrap, groove:uvWrap and groove:footprintFilter hold one of their allowed tokens.",
         "set the attribute to one of the allowed tokens",
         check_allowed_tokens),
    Rule("SurfaceOnMesh", SURFACE, "NotAMesh",
         "GrooveSurfaceAPI is applied to Mesh prims only.",
         "apply GrooveSurfaceAPI to a Mesh prim instead",
         applied_to("GrooveSurfaceAPI", "Mesh")),
    Rule("SurfaceUvPrimvar", SURFACE, "MissingUvPrimvar",
         "The primvar named by groove:uvPrimvar is authored on the surface.",
         "author that texCoord2f[] primvar or name an existing one in "
         "groove:uvPrimvar", check_uv_primvar),
    Rule("SurfaceSetTargets", SURFACE, "BadSetTarget",
         "Every groove:sets target of a surface is a GrooveSet.",
         "make every groove:sets target an existing GrooveSet prim",
         check_set_targets),
    Rule("RenderSettingsOnRenderSettings", RENDER, "NotRenderSettings",
         "GrooveRenderSettingsAPI is applied to RenderSettings prims only.",
         "apply GrooveRenderSettingsAPI to a RenderSettings prim instead",
         applied_to("GrooveRenderSettingsAPI", "RenderSettings")),
    Rule("DisabledEffects", RENDER, "UnknownEffect",
         "groove:disabledEffects names only " + ", ".join(EFFECTS) + ".",
         "keep only " + ", ".join(EFFECTS), check_disabled_effects),
    Rule("OversamplingTolerance", RENDER, "OutOfRange",
         "groove:oversamplingTolerance is finite and > 0.",
         "set groove:oversamplingTolerance > 0 (default 0.25)",
         lower_bound("groove:oversamplingTolerance", 0, strict=True)),
    Rule("MaxOversampling", RENDER, "OutOfRange",
         "groove:maxOversampling is >= 1.",
         "set groove:maxOversampling >= 1 (default 4)",
         lower_bound("groove:maxOversampling", 1, strict=False)),
    Rule("MaxDepth", RENDER, "OutOfRange",
         "groove:maxDepth is in [0, 64].",
         "set groove:maxDepth in [0, 64] (default 8)",
         int_range("groove:maxDepth", 0, 64)),
    Rule("GlossyDirections", RENDER, "OutOfRange",
         f"groove:glossyDirections is in [0, {MAX_GLOSSY_DIRECTIONS}].",
         f"set groove:glossyDirections in [0, {MAX_GLOSSY_DIRECTIONS}] (default 0: off)",
         int_range("groove:glossyDirections", 0, MAX_GLOSSY_DIRECTIONS)),
    Rule("ChordalTolerance", RENDER, "OutOfRange",
         "groove:chordalTolerance is finite and >= 1e-7 (paths are stored as float).",
         "set groove:chordalTolerance >= 1e-7 (default 0.001)",
         lower_bound("groove:chordalTolerance", MIN_CHORDAL_TOLERANCE, strict=False)),
    Rule("GridResolution", SURFACE, "OutOfRange",
         "groove:gridResolution has both counts in [0, 65536] (0 = automatic).",
         "set groove:gridResolution to (0, 0) (automatic) or counts <= 65536",
         at_stage_times(scene_checks.grid_findings, ("groove:gridResolution",))),
    # What the renderer reads besides groove data (docs/input-contract.md).
    Rule("CameraValues", ("Camera",), "OutOfRange",
         "A camera's focalLength and apertures are finite and > 0, its aperture offsets "
         "finite, its clippingRange finite with 0 <= near < far, its exposure in [-128, 128] "
         "with exposure:iso, exposure:time and exposure:responsivity finite and >= 0, "
         "exposure:fStop finite and > 0 and their linear exposure scale finite, and its "
         "world transform invertible, at every authored time.",
         "author finite values in the allowed range (see the message)",
         at_stage_times(scene_checks.camera_findings, scene_checks.CAMERA_ATTRS)),
    Rule("LightValues", ("LightAPI",), "OutOfRange",
         "A light's intensity, diffuse and specular are finite and >= 0, exposure in "
         "[-128, 128], color components finite and >= 0 with intensity * 2^exposure * color "
         "within float range, colorTemperature finite and >= 0, a DistantLight's angle in "
         "[0, 180] degrees, a SphereLight's radius >= 0, the width, height, radius and "
         "length of rect, disk and cylinder lights finite and > 0, ShapingAPI's cone angle "
         "in [0, 180] degrees with softness >= 0 and finite focus and focusTint, and its "
         "world transform invertible, at every authored time.",
         "author finite values in the allowed range (see the message)",
         at_stage_times(scene_checks.light_findings, scene_checks.LIGHT_ATTRS)),
    Rule("PreviewSurfaceValues", ("Shader",), "OutOfRange",
         "A UsdPreviewSurface's diffuseColor, emissiveColor and specularColor are finite and "
         ">= 0, its roughness, metallic, opacity and opacityThreshold in [0, 1], its ior "
         "finite and >= 0, its normal finite, its useSpecularWorkflow 0 or 1.",
         "author finite values in the allowed range (see the message)",
         at_stage_times(scene_checks.preview_surface_findings,
                        tuple(scene_checks.PREVIEW_SURFACE_RANGES))),
    Rule("MeshValues", ("Mesh",), "BadMeshData",
         "A Mesh's points and normals are finite, faceVertexCounts >= 3 sum to the length "
         "of faceVertexIndices, which index the points; creases, corners and holes are "
         "consistent and in range with finite sharpnesses >= 0; subdivisionScheme, "
         "interpolateBoundary, faceVaryingLinearInterpolation and triangleSubdivisionRule "
         "are the schema's tokens; every primvar is finite with indices in range; at every "
         "authored time.",
         "repair the mesh data as the message says",
         at_stage_times(scene_checks.mesh_findings, scene_checks.MESH_ATTRS),
         per_prototype=True),
    Rule("GprimValues", scene_checks.GPRIM_TYPES, "OutOfRange",
         "A Cube, Sphere, Cylinder, Cone, Capsule or Plane has finite sizes >= 0 (size, "
         "radius, radiusTop, radiusBottom, height, width, length) and an axis of X, Y or Z, "
         "at every authored time.",
         "author finite values in the allowed range (see the message)",
         at_stage_times(scene_checks.gprim_findings,
                        scene_checks.GPRIM_SIZES + ("axis",)), per_prototype=True),
    Rule("PointInstancerValues", ("PointInstancer",), "BadInstanceData",
         "A PointInstancer's protoIndices index its prototypes, and positions, "
         "orientations, scales, velocities, accelerations and angularVelocities are finite "
         "with one entry per protoIndices entry (positions always, the others or none), at "
         "every authored time.",
         "author one finite entry per instance and indices into the prototypes relationship",
         at_stage_times(scene_checks.point_instancer_findings,
                        ("protoIndices",) + scene_checks.INSTANCER_ARRAYS)),
    Rule("FiniteTransform", ("Xformable",), "NonFiniteTransform",
         "Every xformOp of a prim holds finite values at every authored time, and so does "
         "their product.",
         "replace NaN and infinite xformOp values with finite numbers",
         scene_checks.transform_findings, per_prototype=True,
         screen=scene_checks.surely_finite_transforms),
    Rule("RenderSettingsResolution", ("RenderSettingsBase",), "OutOfRange",
         "A RenderSettings or RenderProduct resolution has both sides in [1, 65536] pixels.",
         "set resolution to (width, height) with 1 <= each <= 65536",
         at_stage_times(scene_checks.resolution_findings, ("resolution",))),
    Rule("RenderSettingsValues", ("RenderSettingsBase",), "OutOfRange",
         "A RenderSettings or RenderProduct pixelAspectRatio is finite and > 0, its "
         "dataWindowNDC finite with xmin < xmax and ymin < ymax, its "
         "aspectRatioConformPolicy one of UsdRender's tokens and its "
         "driver:parameters:OpenEXR:compression (where authored) one of the OpenEXR "
         "compressions furrow writes, at every authored time.",
         "author finite values in the allowed range (see the message)",
         at_stage_times(scene_checks.render_settings_findings,
                        scene_checks.RENDER_SETTINGS_ATTRS)),
    Rule("RenderSettingsPixelFilter", ("RenderSettings",), "OutOfRange",
         "A RenderSettings prim's furrow:pixelFilter is box, tent, gaussian or "
         "blackman-harris and its furrow:pixelFilterWidth a number of pixels in (0, 16], "
         "at every authored time.",
         "author one of the filter names and a width in (0, 16] pixels (docs/conventions.md)",
         at_stage_times(scene_checks.pixel_filter_findings,
                        (FILTER_ATTR, WIDTH_ATTR))),
    Rule("RenderSettingsSection5Footprint", ("RenderSettings",), "OutOfRange",
         "A RenderSettings prim's furrow:section5Footprint is polygon or segments, at every "
         "authored time.",
         "author polygon (the default) or segments (docs/grooves.md, section 5.6)",
         at_stage_times(scene_checks.section5_footprint_findings, (SECTION5_ATTR,))),
)

RULES_BY_ID = {rule.id: rule for rule in RULES}
