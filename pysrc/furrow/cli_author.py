"""`furrow author`: engrave a groove pattern on a mesh, in a new layer.

    furrow author parallel scene.usda -o grooves.usda --count 20 --angle 45

writes grooves.usda, which sublayers scene.usda (never modified) and adds
GrooveSets and their GrooveProfile under --root, with GrooveSurfaceAPI
applied to the mesh. parallel and tiles write evenly spaced families as
procedural arrays (groove:array:*, one set each) unless --explicit. Exit codes: 0 success, 1 bad arguments or data, 2 a file cannot
be read or written, 130/143 interrupted. Errors are one line on stderr:
``furrow author: error: <file>: <prim>: <message>``. A pattern is sized
before it is built: more paths than `furrow render` accepts in one set
(FURROW_MAX_PATHS_PER_SET), or more memory than the limit
(FURROW_MAX_MEMORY), is refused at once with the estimate.
"""
from __future__ import annotations

import argparse
import functools
import sys
from typing import Callable, NoReturn, Optional, Sequence

from pxr import Sdf, Usd, UsdGeom

from . import patterns
from .author_target import UvScale, check_scope, resolve_target, uv_to_world_scale
from .authoring import (_prim_path, apply_groove_surface, author_over, check_uv_primvar,
                        require_mesh, save_layer)
from .contract import MAX_GRID_PER_SIDE, MAX_SEED, integer, real
from .delegate.limits import Limits
from .errors import EXIT_INVALID, EXIT_UNREADABLE, FurrowError
from .resources import BYTES_PER_AUTHORED_VERTEX, MemoryBudget, format_bytes

PROG = "furrow author"

# Counts are bounded by the render limits in _check_size (with the memory
# estimate); the type only keeps them positive and of sane magnitude. Lengths
# are checked by furrow.patterns, whose messages name the prim.
MAX_COUNT = 2 ** 62
COUNT = integer(1, MAX_COUNT)
_DESCRIPTION = (
    "Engrave a groove pattern on a mesh. The grooves (a GrooveSet, its GrooveProfile and "
    "GrooveSurfaceAPI on the mesh) go into a new layer, -o, that sublayers STAGE; STAGE is "
    "never modified. Lengths (--width, --depth, --spacing, --length, --r-min, --r-max) are in "
    "UV units of the mesh's texture coordinates (--uv-primvar, default st; a mesh without it is "
    "refused with the names of its texture-coordinate primvars), or with --units world in "
    "scene units: each given length is divided by the mesh's UV-to-world scale s = sqrt(world "
    "area / UV area), measured on the mesh in the world (the UV-area-weighted mean of the local "
    "scale sqrt(|dP/du x dP/dv|) of docs/conventions.md); lengths not given keep their UV "
    "defaults, and positions (--bounds, --center) are always UV. When the local scale varies "
    "over the mesh by more than 1%, a warning gives its range: the grooves' world sizes vary "
    "by the same factors. A mesh inside an instance (an instance proxy, read-only) is engraved "
    "on its prototype's source, the prim of this stage that the instance references, inherits "
    "or specializes, so every instance of it gets the grooves, which are then defined inside "
    "that source (--root must lie under it); when there is no such single source, it is "
    "refused naming the instance to make non-instanceable. Exit status: "
    "0 success, 1 bad arguments or data, 2 a file that cannot be read or written, 130/143 "
    "interrupted. Patterns larger than furrow render accepts (FURROW_MAX_PATHS_PER_SET, "
    "FURROW_MAX_PATH_VERTICES, FURROW_MAX_MEMORY) are refused before they are built.")

PROFILES: dict = {
    "v": lambda a: patterns.v_profile(a.width, a.depth),
    "u": lambda a: patterns.u_profile(a.width, a.depth),
    "square": lambda a: patterns.square_profile(a.width, a.depth),
    "ridge": lambda a: patterns.ridge_profile(a.width, a.depth),
    "asym": lambda a: patterns.asymmetric_profile(a.width, a.depth),
}


def add_author_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the `author` verb and its pattern sub-commands to `subparsers`.

    Each sub-command sets args.func(args) -> exit code.
    """
    author = subparsers.add_parser(
        "author", help="engrave a groove pattern on a mesh, in a new layer over a stage",
        description=_DESCRIPTION)
    author.error = _argument_error  # bad arguments: one line, exit 1 (not argparse's 2)
    verbs = author.add_subparsers(dest="pattern", metavar="PATTERN", required=True,
                                  parser_class=_ArgumentParser)
    common = _common_parser()
    for name, (summary, add_arguments, build, size) in _PATTERNS.items():
        parser = verbs.add_parser(name, parents=[common], help=summary,
                                  description=f"{summary}. {_DESCRIPTION}")
        add_arguments(parser)
        parser.set_defaults(func=functools.partial(_run, build=build, size=size))
    return author


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Standalone `furrow author ...` (prog "furrow"); returns the exit code."""
    parser = _ArgumentParser(prog="furrow")
    add_author_parser(parser.add_subparsers(dest="command", metavar="COMMAND", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


# --------------------------------------------------------------------------
# Running a sub-command
# --------------------------------------------------------------------------

def _run(args: argparse.Namespace, build: Callable[[argparse.Namespace], patterns.Pattern],
         size: Callable[[argparse.Namespace], tuple]) -> int:
    try:
        _check_size(args, *size(args))
    except FurrowError as exc:
        return _fail(str(exc), exc.exit_code)
    try:
        stage = author_over(args.stage, args.output)
    except OSError as exc:
        return _fail(f"{exc.filename}: {exc.strerror}", EXIT_UNREADABLE)
    except ValueError as exc:
        return _fail(str(exc), EXIT_INVALID)
    try:
        groove_sets, count, target = _author(stage, args, build)
    except ValueError as exc:
        return _fail(f"{args.stage}: {exc}", EXIT_INVALID)
    except Exception as exc:  # noqa: BLE001 - the CLI never shows a traceback
        return _fail(f"{args.stage}: unexpected {type(exc).__name__}: {' '.join(str(exc).split())}",
                     EXIT_INVALID)
    try:
        save_layer(stage.GetRootLayer())
    except OSError as exc:  # exc.filename may be save_layer's hidden temporary
        return _fail(f"{args.output}: {exc.strerror}", EXIT_UNREADABLE)
    source = "" if target.instance is None else (
        f" (the source of instance {target.instance.GetPath()}'s prototype: every instance of it "
        "is engraved)")
    sets = ", ".join(str(s.GetPath()) for s in groove_sets)
    print(f"{PROG}: wrote {args.output}: {count} grooves in {sets} on "
          f"{target.mesh.GetPath()}{source}", file=sys.stderr)
    return 0


def _check_size(args: argparse.Namespace, paths: int, vertices: int) -> None:
    """Refuse a pattern that furrow render would refuse (the same limits),
    or whose layer would not fit in memory, before building anything."""
    limits = Limits.from_env()
    estimate = vertices * BYTES_PER_AUTHORED_VERTEX
    for what, size, limit, var in (
            ("paths", paths, limits.paths_per_set, "FURROW_MAX_PATHS_PER_SET"),
            ("path vertices", vertices, limits.path_vertices, "FURROW_MAX_PATH_VERTICES")):
        if size > limit:
            raise FurrowError(f"the {args.pattern} pattern would have {size} {what}, over the "
                              f"limit of {limit} that furrow render accepts (raise {var} to "
                              f"allow more); its layer needs an estimated "
                              f"{format_bytes(estimate)}")
    MemoryBudget().add(estimate, f"the {args.pattern} pattern's {paths} paths ({vertices} "
                                 "vertices)")


def _default_root(stage: Usd.Stage, scope) -> Sdf.Path:
    """<scope>/Grooves for an instance's source (the grooves must be inside
    it); else <defaultPrim>/Grooves, so that referencing the layer through
    its defaultPrim keeps the grooves; /Grooves when there is no defaultPrim."""
    default = stage.GetDefaultPrim()
    parent = scope or (default.GetPath() if default else Sdf.Path.absoluteRootPath)
    return parent.AppendChild("Grooves")


def _author(stage: Usd.Stage, args: argparse.Namespace, build):
    """Author the pattern into the stage's edit target; ValueError on bad
    data. Returns the GrooveSet, its path count and the author_target.Target."""
    named = _find_mesh(stage, args.mesh)
    require_mesh(named)
    target = resolve_target(named)
    mesh = target.mesh
    uv_primvar = _setting(mesh, "groove:uvPrimvar", args.uv_primvar, "st")
    check_uv_primvar(named, uv_primvar)
    scale = uv_to_world_scale(named, uv_primvar) if args.units == "world" else None
    if scale is not None and not scale.uniform:
        _warn_scale(named, scale)
    _lengths_in_uv(args, scale)
    root = _prim_path(args.root) if args.root else _default_root(stage, target.scope)
    check_scope(target, "--root", root)
    check_scope(target, "--material", _prim_path(args.material) if args.material else None)
    set_path = root.AppendChild(args.name or args.pattern)
    try:
        pattern, profile = build(args), PROFILES[args.profile](args)
    except ValueError as exc:
        raise ValueError(f"{set_path}: {exc}") from exc
    facets = len(profile) - 1
    materials = [args.material] if args.material else []
    groove_sets = patterns.author_pattern(
        stage, set_path, pattern, profile, materials=materials,
        facet_material_indices=[0] * facets if materials else None)
    apply_groove_surface(
        mesh, groove_sets, append=True, uv_primvar=uv_primvar,
        grid_resolution=_setting(mesh, "groove:gridResolution", args.grid, (0, 0)),
        uv_wrap=_setting(mesh, "groove:uvWrap", args.uv_wrap, "none"))
    return groove_sets, pattern.groove_count, target


def _lengths_in_uv(args: argparse.Namespace, scale: Optional[UvScale]) -> None:
    """Every length option of the pattern in UV units: a given one divided
    by the UV-to-world scale when in scene units, one not given its UV
    default (args.uv_defaults, from _add_length)."""
    for name, default in args.uv_defaults.items():
        value = getattr(args, name)
        if value is None:
            value = default
        elif scale is not None:
            value = tuple(v / scale.value for v in value) if isinstance(value, (list, tuple)) \
                else value / scale.value
        setattr(args, name, value)


def _warn_scale(mesh: Usd.Prim, scale: UvScale) -> None:
    print(f"{PROG}: warning: {mesh.GetPath()}: the UV-to-world scale varies over the mesh from "
          f"{scale.lo:.4g} to {scale.hi:.4g} scene units per UV unit; lengths were converted with "
          f"its UV-area-weighted value {scale.value:.4g}, so the grooves' world sizes range from "
          f"{scale.lo / scale.value:.3g} to {scale.hi / scale.value:.3g} times the ones given",
          file=sys.stderr)


def _find_mesh(stage: Usd.Stage, path: Optional[str]) -> Usd.Prim:
    if path is None:
        mesh = next((p for p in stage.Traverse() if p.IsA(UsdGeom.Mesh)), None)
        if mesh is None:
            raise ValueError("/: the stage has no Mesh prim; nothing to engrave")
        return mesh
    prim = stage.GetPrimAtPath(_prim_path(path))
    if not prim:
        raise ValueError(f"{path}: no prim at this path (--mesh)")
    return prim


def _setting(mesh: Usd.Prim, name: str, value, default):
    """The option's value, else the mesh's current one (kept over an asset)."""
    if value is not None:
        return value
    attr = mesh.GetAttribute(name)
    current = attr.Get() if attr else None
    return default if current is None else current


def _fail(message: str, code: int) -> int:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return code


def _argument_error(message: str) -> NoReturn:
    raise SystemExit(_fail(message, EXIT_INVALID))


class _ArgumentParser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors print one line and exit 1."""

    def error(self, message: str) -> NoReturn:
        _argument_error(message)


# --------------------------------------------------------------------------
# Arguments
# --------------------------------------------------------------------------

def _common_parser() -> argparse.ArgumentParser:
    common = _ArgumentParser(add_help=False)
    common.add_argument("stage", metavar="STAGE",
                        help="input USD stage; read only, never modified")
    common.add_argument("-o", "--output", metavar="LAYER.usda", required=True,
                        help="new layer file to write; it sublayers STAGE, so opening it shows "
                             "STAGE plus the grooves (replaced if it exists; never STAGE itself)")
    common.add_argument("--mesh", metavar="PRIM_PATH",
                        help="Mesh prim to engrave (default: the first Mesh on the stage)")
    common.add_argument("--profile", choices=sorted(PROFILES), default="v",
                        help="cross-section shape: v (V groove), u (rounded, 8 facets), square "
                             "(vertical walls), ridge (protruding), asym (V with its deepest "
                             "point at 1/4 of the width) (default: v)")
    common.add_argument("--units", choices=("uv", "world"), default="uv",
                        help="unit of the length options: uv (the mesh's texture coordinates) "
                             "or world (scene units, converted with the mesh's UV-to-world "
                             "scale; see above) (default: uv)")
    _add_length(common, "--width", 0.01, "cross-section width, UV units or scene units "
                                          "(--units) (default: 0.01 UV units)")
    _add_length(common, "--depth", 0.005, "cross-section depth into the surface, UV units or "
                                           "scene units (--units); for ridge, its height above "
                                           "the surface (default: 0.005 UV units)")
    common.add_argument("--material", metavar="PRIM_PATH",
                        help="UsdShade Material for every facet of the cross-section "
                             "(default: the mesh's own bound material)")
    common.add_argument("--root", metavar="PRIM_PATH",
                        help="prim under which the GrooveSet and GrooveProfile are defined "
                             "(default: <defaultPrim>/Grooves, or /Grooves without one)")
    common.add_argument("--name", metavar="NAME",
                        help="GrooveSet prim name; the profile is NAMEProfile "
                             "(default: the pattern name, e.g. parallel)")
    common.add_argument("--uv-primvar", metavar="NAME",
                        help="texCoord2f (or float2) primvar of the mesh that defines UV space; "
                             "when it is missing, the error names the mesh's ones "
                             "(default: the mesh's current groove:uvPrimvar, else st)")
    common.add_argument("--uv-wrap", choices=("none", "repeat"),
                        help="none: grooves exist where their paths are; repeat: the pattern "
                             "repeats with period 1 in u and v (default: the mesh's current "
                             "groove:uvWrap, else none)")
    common.add_argument("--grid", type=integer(0, MAX_GRID_PER_SIDE), nargs=2,
                        metavar=("NU", "NV"),
                        help="cells of the groove acceleration grid, 0 0 = automatic "
                             "(default: the mesh's current groove:gridResolution, else 0 0)")
    return common


def _add_explicit(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--explicit", action="store_true",
                        help="write every groove as an explicit path (default: evenly spaced "
                             "families of translated copies as procedural arrays, "
                             "groove:array:*, one GrooveSet each)")


def _add_length(parser: argparse.ArgumentParser, flag: str, default, help: str,
                **kwargs) -> None:
    """A length option, in --units: parsed as given (None when absent) and
    converted to UV by _lengths_in_uv, which fills in its UV `default`."""
    kwargs.setdefault("metavar", "LENGTH")
    action = parser.add_argument(flag, type=float, help=help, **kwargs)
    parser.set_defaults(uv_defaults={**(parser.get_default("uv_defaults") or {}),
                                     action.dest: default})


def _add_bounds(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--bounds", type=real(), nargs=4, default=(0.0, 0.0, 1.0, 1.0),
                        metavar=("U0", "V0", "U1", "V1"),
                        help=f"UV rectangle {what} (default: 0 0 1 1, the unit square)")


def _parallel_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--count", type=COUNT, default=16, help="number of grooves (default: 16)")
    parser.add_argument("--angle", type=real(), default=0.0, metavar="DEG",
                        help="direction of the grooves, degrees counter-clockwise from +u (default: 0)")
    _add_length(parser, "--spacing", None, "distance between neighbouring grooves, UV units or "
                                           "scene units (default: the rectangle's width across "
                                           "the grooves / count)")
    _add_length(parser, "--length", None, "length of every groove, UV units or scene units, "
                                          "centred on the rectangle (default: each groove is "
                                          "clipped to the rectangle)")
    _add_explicit(parser)
    _add_bounds(parser, "covered by the grooves")


def _tiles_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--nu", type=COUNT, default=4, help="tiles along u (default: 4)")
    parser.add_argument("--nv", type=COUNT, default=8, help="tiles along v (default: 8)")
    parser.add_argument("--brick-offset", type=float, default=0.0, metavar="FRACTION",
                        help="shift of the vertical joints of odd rows, in tile widths, "
                             "0 <= FRACTION < 1; 0.5 = running bond (default: 0, a grid)")
    parser.add_argument("--border", action="store_true",
                        help="also groove the rectangle's outline (default: inner joints only)")
    _add_explicit(parser)
    _add_bounds(parser, "divided into tiles")


def _circles_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--count", type=COUNT, default=20, help="number of circles (default: 20)")
    _add_length(parser, "--r-min", 0.1, "radius of the innermost circle, UV units or scene units "
                                        "(default: 0.1 UV units)")
    _add_length(parser, "--r-max", 0.45, "radius of the outermost circle, UV units or scene units "
                                         "(default: 0.45 UV units)")
    parser.add_argument("--center", type=real(), nargs=2, default=(0.5, 0.5), metavar=("U", "V"),
                        help="centre of the circles, UV (default: 0.5 0.5)")
    parser.add_argument("--segments", type=integer(3, MAX_COUNT), metavar="N",
                        help="make each circle a polyline of N >= 3 vertices "
                             "(default: an exact-ish periodic Bezier of 4 arcs)")


def _scratches_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--count", type=COUNT, default=50,
                        help="number of scratches (default: 50)")
    parser.add_argument("--seed", type=integer(0, MAX_SEED), default=0,
                        help="random seed, integer >= 0; equal seeds give equal scratches (default: 0)")
    _add_length(parser, "--length", (0.05, 0.3), "range of scratch lengths, UV units or scene "
                                                 "units (default: 0.05 0.3 UV units)",
                nargs=2, metavar=("MIN", "MAX"))
    parser.add_argument("--bends", type=integer(0, MAX_COUNT), nargs=2, default=(0, 3),
                        metavar=("MIN", "MAX"),
                        help="range of bends per scratch (default: 0 3)")
    parser.add_argument("--max-bend", type=real(0, 180), default=20.0, metavar="DEG",
                        help="largest turn at a bend, degrees, 0 <= DEG < 180 (default: 20)")
    _add_bounds(parser, "where scratches start")


def _bounds(args: argparse.Namespace):
    u0, v0, u1, v1 = args.bounds
    return (u0, v0), (u1, v1)


def _tiles_size(a: argparse.Namespace) -> tuple:
    """Paths and vertices of patterns.tiles, at most: the joints across the
    rectangle (and the outline), plus one short vertical joint per tile of
    a brick bond."""
    paths = a.nu + a.nv + 2 + (a.nu * a.nv if a.brick_offset else 0)
    return paths, 2 * paths


# name -> (summary, add_arguments, build(args) -> Pattern, size(args) -> (paths, vertices))
_PATTERNS = {
    "parallel": (
        "evenly spaced straight grooves at an angle",
        _parallel_arguments,
        lambda a: patterns.parallel(a.count, a.angle, spacing=a.spacing, length=a.length,
                                    bounds=_bounds(a), array=not a.explicit),
        lambda a: (a.count, 2 * a.count),
    ),
    "tiles": (
        "joints of a grid of tiles, optionally a brick bond",
        _tiles_arguments,
        lambda a: patterns.tiles(a.nu, a.nv, a.brick_offset, bounds=_bounds(a), border=a.border,
                                 array=not a.explicit),
        _tiles_size,
    ),
    "circles": (
        "concentric closed grooves (vinyl-like)",
        _circles_arguments,
        lambda a: patterns.circles(a.count, a.r_min, a.r_max, center=a.center, segments=a.segments),
        lambda a: (a.count, a.count * (a.segments or 12)),  # 4 periodic Bezier arcs: 12
    ),
    "scratches": (
        "random bent scratches, deterministic per seed",
        _scratches_arguments,
        lambda a: patterns.scratches(a.count, a.seed, length=a.length, bends=a.bends,
                                     max_bend_deg=a.max_bend, bounds=_bounds(a)),
        lambda a: (a.count, a.count * (max(a.bends) + 2)),
    ),
}
