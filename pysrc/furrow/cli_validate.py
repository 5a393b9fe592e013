"""`furrow validate FILE... [--format text|json]`: check scenes against
furrow's rules (run through USD's UsdValidation framework).

Exit status: 0 no errors, 1 errors found, 2 a file cannot be opened or parsed,
130 / 143 interrupted (SIGINT / SIGTERM).
"""
import argparse
import sys

from .errors import EXIT_INVALID, EXIT_UNREADABLE
from .validation import UNREADABLE, format_json, format_text, validate_file


def add_validate_parser(subparsers) -> argparse.ArgumentParser:
    """Add the `validate` verb to an argparse subparsers object."""
    parser = subparsers.add_parser(
        "validate", help="check USD files against furrow's rules",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("files", nargs="+", metavar="FILE",
                        help="USD file (.usd, .usda, .usdc, .usdz)")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="output format (default: text)")
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Validate args.files, print the report, return the exit status."""
    issues = [issue for path in args.files for issue in validate_file(path)]
    if args.format == "json":
        print(format_json(issues))
    else:
        print(format_text(issues, len(args.files)))
    if any(issue.rule == UNREADABLE for issue in issues):
        return EXIT_UNREADABLE
    return EXIT_INVALID if any(i.severity == "error" for i in issues) else 0


def main(argv=None) -> int:
    """Standalone entry point: `furrow validate ...`."""
    parser = argparse.ArgumentParser(prog="furrow")
    add_validate_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
