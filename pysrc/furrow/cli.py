"""The furrow command line: render, farm, validate, author (in the spirit of
usdrecord / husk). Every error is one line on stderr and an exit code:
0 success, 1 invalid data or arguments, 2 a file that cannot be read or
written, 130 / 143 interrupted by SIGINT / SIGTERM (docs/input-contract.md)."""
import argparse
import collections
import dataclasses
import math
import os
import sys

from . import __version__
from .contract import (EXIT_CODES_HELP, EXR_COMPRESSIONS, MAX_GLOSSY_DIRECTIONS,
                       MAX_PIXELS_PER_SIDE, MAX_SEED, MAX_SPP, MAX_THREADS, MIN_CHORDAL_TOLERANCE, SECTION5_FOOTPRINTS,
                       integer, real)
from .errors import EXIT_INVALID, FurrowError
from .resources import format_bytes
from .frames import has_frame_token

EXIT_CODES = """exit codes:
  0    success
  1    invalid data or arguments (a validation error, a bad option)
  2    a file that cannot be read (a missing or unparsable stage, an
       output folder that does not exist)
  130  interrupted"""

_RENDER_HELP = """\
Render a USD stage with the furrow groove renderer.

The camera and resolution default to the stage's UsdRenderSettings prim
(--settings, else the renderSettingsPrimPath metadata, else the only one),
else the first UsdGeomCamera and 512x512. Without -o the outputs are the
settings' RenderProducts: one multi-channel OpenEXR per product, its
RenderVars as channels (docs/pipeline.md). --frames renders a sequence;
output names take $F4 / #### frame tokens. --spp 1 traces one ray through
the pixel centre whose footprint is the whole pixel (pixels on silhouettes
get --edge-spp strata); larger counts are stratified over the pixel filter's
support (--filter; the box by default). Outputs: .exr is linear 32-bit
float RGBA, .png an sRGB 8-bit preview. Outputs are checked before any
work (extension, folder, permission); all of them (images and --stats) are
written to hidden temporaries in their folders and renamed into place
together when complete, or not at all. Memory is estimated before it is
allocated and refused above FURROW_MAX_MEMORY (default: half the physical
memory).

""" + EXIT_CODES_HELP


def _add_render_parser(sub):
    p = sub.add_parser("render", help="render a stage to .exr/.png",
                       description=_RENDER_HELP, epilog=EXIT_CODES,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", metavar="STAGE", help="USD stage to render (.usda/.usdc/.usd)")
    p.add_argument("-o", "--output", action="append", metavar="OUT",
                   help="output image (.exr or .png); repeat for several formats (default: "
                   "the render settings' RenderProducts)")
    add_frame_options(p)
    add_verbosity_options(p)
    p.set_defaults(func=_run_render)


def add_verbosity_options(p):
    p.add_argument("-v", "--verbose", action="count", default=0,
                   help="say more: every output written, with its channels")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="errors only (no progress, no summary line)")


def add_frame_options(p):
    """The options of one frame's render, shared by render and farm."""
    p.add_argument("--settings", metavar="PRIM_PATH",
                   help="RenderSettings prim (default: the stage's renderSettingsPrimPath, "
                   "else the only RenderSettings)")
    p.add_argument("--camera", metavar="PRIM_PATH", help="camera prim (default: settings, "
                   "else the first camera)")
    p.add_argument("--res", nargs=2, type=integer(1, MAX_PIXELS_PER_SIDE), metavar=("W", "H"),
                   help=f"resolution in pixels, 1 to {MAX_PIXELS_PER_SIDE} per side")
    p.add_argument("--spp", type=integer(1, MAX_SPP), default=1,
                   help=f"samples per pixel, 1 to {MAX_SPP} (default 1)")
    when = p.add_mutually_exclusive_group()
    when.add_argument("--frame", type=real(), metavar="TIME",
                      help="time code to render, a finite number (default: the stage's "
                      "earliest time)")
    when.add_argument("--frames", metavar="RANGE",
                      help="frames to render: 1-240, 1-240x2 (every 2nd), lists 1-10,20")
    p.add_argument("--motion-samples", type=integer(1, MAX_SPP), default=1, metavar="N",
                   help="motion blur: average N renders at times spread over the camera's "
                   "shutter:open..shutter:close around the frame (default 1: the instant; "
                   "off where the settings say disableMotionBlur)")
    p.add_argument("--threads", type=integer(0, MAX_THREADS), default=0,
                   help=f"worker threads, 0 to {MAX_THREADS} (default 0: all cores)")
    p.add_argument("--seed", type=integer(0, MAX_SEED), default=0,
                   help="random seed, 0 to 2^64-1 (default 0); renders are "
                   "identical for a given seed whatever the thread count")
    p.add_argument("--method", choices=["grooves", "geometry"], default="grooves",
                   help="grooves: the paper's per-footprint algorithm (default); geometry: "
                   "grooves built as triangles, the reference")
    p.add_argument("--adaptive", action="store_true",
                   help="the paper's baseline: refine pixels whose samples differ, up to --spp "
                   "(a first pass of at most 4 samples; pixels above 5%% contrast get all)")
    p.add_argument("--edge-spp", type=integer(1, MAX_SPP), default=16, metavar="N",
                   help="at --spp 1, pixels on a coverage edge (their centre ray meets another "
                   "mesh, or the background, than a neighbour's: silhouettes) or, on a grooved "
                   "surface, on a hard shadow's edge (other point or sharp distant lights reach "
                   "their centre than a neighbour's) are re-sampled with N strata (default 16; "
                   "1 = off). Counted in --stats as edge_pixels")
    p.add_argument("--chordal-tolerance", type=real(MIN_CHORDAL_TOLERANCE, math.inf),
                   metavar="UV",
                   default=None,
                   help="--method geometry: Bezier and periodic paths are tessellated to this "
                   "chordal tolerance in UV units, >= 1e-7 (default: the render settings' "
                   "groove:chordalTolerance, else 1e-3); reported in --stats")
    p.add_argument("--exr-compression", choices=EXR_COMPRESSIONS, metavar="NAME",
                   help="every EXR's compression, OpenImageIO's names: "
                   f"{', '.join(EXR_COMPRESSIONS)} (default: each RenderProduct's "
                   "driver:parameters:OpenEXR:compression, else zip). pxr24, dwaa and dwab "
                   "are lossy; rle is the fastest lossless one")
    p.add_argument("--stats", metavar="FILE.json", help="write render statistics as JSON: "
                   "timings, the effects simulated and why, work counters, memory (measured "
                   "and estimated), warnings")
    p.add_argument("--filter", metavar="NAME[:WIDTH]", default=None,
                   help="pixel filter, over the render settings' furrow:pixelFilter and "
                   "furrow:pixelFilterWidth: box (default, width 1), tent (2), gaussian (2, "
                   "sigma = width / 4, truncated at +-width / 2), blackman-harris (3); WIDTH in "
                   "pixels, in (0, 16]. Samples are drawn from the filter; at --spp 1 the "
                   "groove kernel weighs the footprint, the filter's support, by it "
                   "(docs/conventions.md)")
    p.add_argument("--section5-footprint", choices=SECTION5_FOOTPRINTS, default=None,
                   help="how a footprint holding crossing grooves or a groove end (paper "
                   "section 5) is measured, over the render settings' "
                   "furrow:section5Footprint: polygon (default: the exact projected pixel, "
                   "ratios by area) or segments (the paper's 5.6 alternative: the footprint's "
                   "two axes, ratios by length, combined by Jones-Perry weighting; faster, "
                   "less accurate, docs/accuracy.md)")
    p.add_argument("--glossy-directions", type=integer(0, MAX_GLOSSY_DIRECTIONS), default=None,
                   metavar="N",
                   help="glossy and diffuse inter-reflection (section 6.3), over the render "
                   "settings' groove:glossyDirections: N directions (unitless, 0 to "
                   f"{MAX_GLOSSY_DIRECTIONS}) sampled from the UsdPreviewSurface lobe of each "
                   "glossy (0 < roughness) facet portion, ground or surface at a chain's first "
                   "bounce, one at each later bounce, within groove:maxDepth (default 0: off, "
                   "glossy surfaces lit directly only; docs/grooves.md)")
    p.add_argument("--effects", metavar="LIST", default="",
                   help="override the render settings' groove effects, e.g. "
                   "'masking=off,shadowing=off'; effects: masking, shadowing, peaks, "
                   "intersections, ends, oversampling, indirect, transmission, glossy_indirect. An effect that "
                   "is on is still only simulated where the scene calls for it")


def request_from_args(args):
    """The RenderRequest of the shared frame options (frame left unset)."""
    from .delegate.render_settings_adapter import parse_effects
    from .pixel_filter import parse_filter
    from .render import RenderRequest
    try:
        effects = parse_effects(args.effects)
    except ValueError as e:
        raise FurrowError(f"--effects: {e}") from None
    try:
        pixel_filter = parse_filter(args.filter) if args.filter is not None else None
    except ValueError as e:
        raise FurrowError(f"--filter: {e}") from None
    quiet = getattr(args, "quiet", False)
    return RenderRequest(
        stage=args.stage, outputs=args.output or [], products=not args.output, camera=args.camera,
        resolution=tuple(args.res) if args.res else None, spp=args.spp, frame=args.frame,
        threads=args.threads, seed=args.seed, method=args.method, stats=args.stats,
        progress=not quiet and sys.stderr.isatty(),
        alf_progress=not quiet and not sys.stderr.isatty(), effects=effects,
        adaptive=args.adaptive, chordal_tolerance=args.chordal_tolerance,
        edge_spp=args.edge_spp, settings=args.settings, motion_samples=args.motion_samples,
        exr_compression=args.exr_compression, pixel_filter=pixel_filter,
        section5_footprint=args.section5_footprint, glossy_directions=args.glossy_directions)


def frames_of(args) -> list:
    """--frames as a list of time codes, else [--frame] (None: earliest)."""
    from .frames import parse_frames
    return parse_frames(args.frames) if args.frames else [args.frame]


def plan_sequence(req, frames) -> dict:
    """frame -> the outputs render() will write (render.planned_outputs);
    refuses a sequence whose frames would overwrite each other's files."""
    from .render import planned_outputs
    from .stage_io import open_stage
    stage = open_stage(req.stage)
    plans = {f: planned_outputs(dataclasses.replace(req, frame=f), stage) for f in frames}
    paths = [p["path"] for ps in plans.values() for p in ps]
    if req.stats and len(frames) > 1 and not has_frame_token(req.stats):
        paths += [req.stats, req.stats]  # every frame would write the one --stats file
    dup = next((p for p, n in collections.Counter(paths).items() if n > 1), None)
    if dup:
        raise FurrowError("several frames write this same file: give the output name a "
                          "frame token ($F4 or ####)", file=dup)
    return plans


def summary_line(stats, frame=None) -> str:
    outs = ", ".join(o for p in stats["products"] for o in p["outputs"])
    w, h = stats["resolution"]
    at = "" if frame is None else f"frame {frame:g}: "
    geo = stats.get("geometry")
    build = "" if not geo else (f" (geometry build {geo['build_seconds']:.3f} s, "
                                f"{geo['triangles']} triangles, peak "
                                f"{format_bytes(geo['peak_bytes'])})")
    return (f"{at}{outs} ({w}x{h}, {stats['spp']} spp, load {stats['load_seconds']:.3f} s"
            f"{build}, render {stats['render_seconds']:.3f} s)")


def _run_render(args) -> int:
    from .render import render
    base = request_from_args(args)
    frames = frames_of(args)
    if len(frames) > 1:
        plan_sequence(base, frames)
    for frame in frames:
        outcome = render(dataclasses.replace(base, frame=frame))
        stats = outcome.stats
        for line in outcome.warnings:  # warnings are shown even with -q
            print(f"furrow render: warning: {line}", file=sys.stderr)
        if not args.quiet:
            print(f"furrow render: {summary_line(stats, frame if args.frames else None)}",
                  file=sys.stderr)
        if args.verbose:
            for product in stats["products"]:
                print(f"  {', '.join(product['outputs'])}: {product['resolution'][0]}x"
                      f"{product['resolution'][1]}, camera {product['camera']}, channels "
                      f"{' '.join(product['channels'])}", file=sys.stderr)
    return 0


class _Parser(argparse.ArgumentParser):
    """Bad arguments are invalid input: one line and exit 1 (not argparse's 2,
    which furrow reserves for unreadable files)."""

    def error(self, message):
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(EXIT_INVALID)


def build_parser() -> argparse.ArgumentParser:
    from .cli_author import add_author_parser
    from .cli_validate import add_validate_parser
    parser = _Parser(
        prog="furrow", epilog=EXIT_CODES, formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Grooves, scratches, tiles and engravings that render correctly at every "
                    "scale, straight from USD (Bosch et al.).")
    parser.add_argument("--version", action="version", version=f"furrow {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                parser_class=_Parser)
    _add_render_parser(sub)
    from .cli_farm import add_farm_parser; add_farm_parser(sub)  # noqa: E702
    add_validate_parser(sub)
    add_author_parser(sub)
    from .bench import add_bench_parser; add_bench_parser(sub)  # noqa: E702
    return parser


def main(argv=None) -> int:
    from .interrupts import Interrupted, raise_on_signals
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help (0) or a usage error (1, already printed)
        return e.code
    try:
        with raise_on_signals():
            return args.func(args)
    except FurrowError as e:
        print(f"furrow {args.command}: error: {_one_line(e)}", file=sys.stderr)
        return e.exit_code
    except Interrupted as e:
        print(f"furrow {args.command}: interrupted ({e})", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        print(f"furrow {args.command}: interrupted (SIGINT)", file=sys.stderr)
        return 130
    except MemoryError:
        print(f"furrow {args.command}: error: out of memory (lower the resolution or the data "
              "size, or lower FURROW_MAX_MEMORY so that the estimate refuses it)",
              file=sys.stderr)
        return EXIT_INVALID
    except (ValueError, RuntimeError, OSError) as e:  # from the core, USD or the file system
        print(f"furrow {args.command}: error: {_one_line(e)}", file=sys.stderr)
        return EXIT_INVALID
    except Exception as e:  # noqa: BLE001 - the contract: one line, never a traceback
        print(f"furrow {args.command}: error: unexpected {type(e).__name__}: {_one_line(e)}",
              file=sys.stderr)
        return EXIT_INVALID


def _one_line(err: Exception) -> str:
    """An exception's message on one line (USD's errors span several)."""
    return " ".join(str(err).split())


def run():
    """The `furrow` command: main(), and after an interrupt a prompt exit
    without the interpreter's teardown (unloading USD and TBB can take
    longer than the 0.5 s in which a stopped render must be gone; every
    temporary is already removed and the streams are flushed here)."""
    code = main()
    if code in (130, 143):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


if __name__ == "__main__":
    run()
