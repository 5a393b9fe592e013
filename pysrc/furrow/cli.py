"""The furrow command line: render, validate, author (in the spirit of
usdrecord / husk). Every error is one line on stderr and an exit code:
0 success, 1 invalid data or arguments, 2 a file that cannot be read."""
import argparse
import sys

from .errors import EXIT_INVALID, FurrowError

_RENDER_HELP = """\
Render a USD stage with the furrow groove renderer.

The camera and resolution default to the stage's UsdRenderSettings prim,
else the first UsdGeomCamera and 512x512. --spp 1 traces one ray through
the pixel centre whose footprint is the whole pixel (pixels on silhouettes
get --edge-spp strata); larger counts are stratified over the pixel (box
filter). Outputs: .exr is linear 32-bit
float RGBA, .png an sRGB 8-bit preview; every file is written to a
temporary name and renamed when complete."""


def _add_render_parser(sub):
    p = sub.add_parser("render", help="render a stage to .exr/.png",
                       description=_RENDER_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", metavar="STAGE", help="USD stage to render (.usda/.usdc/.usd)")
    p.add_argument("-o", "--output", action="append", required=True, metavar="OUT",
                   help="output image (.exr or .png); repeat for several formats")
    p.add_argument("--camera", metavar="PRIM_PATH", help="camera prim (default: settings, "
                   "else the first camera)")
    p.add_argument("--res", nargs=2, type=int, metavar=("W", "H"), help="resolution in pixels")
    p.add_argument("--spp", type=int, default=1, help="samples per pixel (default 1)")
    p.add_argument("--frame", type=float, metavar="TIME",
                   help="time code to render (default: the stage's earliest time)")
    p.add_argument("--threads", type=int, default=0, help="worker threads (default: all cores)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0); renders are "
                   "identical for a given seed whatever the thread count")
    p.add_argument("--method", choices=["grooves", "geometry"], default="grooves",
                   help="grooves: the paper's per-footprint algorithm (default); geometry: "
                   "grooves built as triangles, the reference")
    p.add_argument("--adaptive", action="store_true",
                   help="the paper's baseline: refine pixels whose samples differ, up to --spp "
                   "(a first pass of at most 4 samples; pixels above 5%% contrast get all)")
    p.add_argument("--edge-spp", type=int, default=16, metavar="N",
                   help="at --spp 1, pixels on a coverage edge (their centre ray meets another "
                   "mesh, or the background, than a neighbour's: silhouettes) are re-sampled "
                   "with N strata (default 16; 1 = off). Counted in --stats as edge_pixels")
    p.add_argument("--chordal-tolerance", type=float, metavar="UV", default=None,
                   help="--method geometry: Bezier and periodic paths are tessellated to this "
                   "chordal tolerance in UV units (default: the render settings' "
                   "groove:chordalTolerance, else 1e-3); reported in --stats")
    p.add_argument("--stats", metavar="FILE.json", help="write render statistics as JSON: "
                   "timings, the effects simulated and why, work counters, memory")
    p.add_argument("--effects", metavar="LIST", default="",
                   help="override the render settings' groove effects, e.g. "
                   "'masking=off,shadowing=off'; effects: masking, shadowing, peaks, "
                   "intersections, ends, oversampling, indirect, transmission. An effect that "
                   "is on is still only simulated where the scene calls for it")
    p.set_defaults(func=_run_render)


def _run_render(args) -> int:
    from .delegate.render_settings_adapter import parse_effects
    from .render import RenderRequest, render
    try:
        effects = parse_effects(args.effects)
    except ValueError as e:
        raise FurrowError(f"--effects: {e}") from None
    req = RenderRequest(
        stage=args.stage, outputs=args.output, camera=args.camera,
        resolution=tuple(args.res) if args.res else None, spp=args.spp, frame=args.frame,
        threads=args.threads, seed=args.seed, method=args.method, stats=args.stats,
        progress=sys.stderr.isatty(), effects=effects, adaptive=args.adaptive,
        chordal_tolerance=args.chordal_tolerance, edge_spp=args.edge_spp)
    outcome = render(req)
    for line in outcome.warnings:
        print(f"furrow render: warning: {line}", file=sys.stderr)
    st = outcome.stats
    print(f"furrow render: {', '.join(args.output)} ({st['resolution'][0]}x"
          f"{st['resolution'][1]}, {st['spp']} spp, {st['render_seconds']:.3f} s)",
          file=sys.stderr)
    return 0


class _Parser(argparse.ArgumentParser):
    """Bad arguments are invalid input: one line and exit 1 (not argparse's 2,
    which furrow reserves for unreadable files)."""

    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(EXIT_INVALID)


def build_parser() -> argparse.ArgumentParser:
    from .cli_author import add_author_parser
    from .cli_validate import add_validate_parser
    parser = _Parser(
        prog="furrow",
        description="Grooves, scratches, tiles and engravings that render correctly at every "
                    "scale, straight from USD (Bosch et al.).")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                parser_class=_Parser)
    _add_render_parser(sub)
    add_validate_parser(sub)
    add_author_parser(sub)
    from .bench import add_bench_parser; add_bench_parser(sub)  # noqa: E702
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except FurrowError as e:
        print(f"furrow {args.command}: error: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        print(f"furrow {args.command}: interrupted", file=sys.stderr)
        return 130
    except (ValueError, RuntimeError, OSError) as e:  # from the core or the file system
        print(f"furrow {args.command}: error: {e}", file=sys.stderr)
        return EXIT_INVALID


if __name__ == "__main__":
    sys.exit(main())
