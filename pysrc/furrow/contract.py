"""The input contract of the command line (docs/input-contract.md).

Every numeric flag is parsed by one of the argparse types below, so a value
out of its range is refused while the arguments are parsed, before a stage
is opened, with one line naming the flag, the value and the allowed range.
The ranges are what the render core accepts (the bindings check them
again) and what the memory limits (resources.py) can then bound.
"""
import argparse
import math

from .errors import FurrowError

MAX_PIXELS_PER_SIDE = 65536   # the core's image buffers index rows with int
MAX_SPP = 65536
MAX_THREADS = 4096
MAX_SEED = 2 ** 64 - 1        # the core's counter-based RNG takes a uint64 seed
MAX_GRID_PER_SIDE = 65536     # groove grid cells; the memory budget bounds the product
# Paths are stored as float32 (~6e-8 apart near 1): a finer chordal
# tolerance means nothing, and tessellating to it exhausts memory first.
MIN_CHORDAL_TOLERANCE = 1e-7
# OpenEXR compressions by OpenImageIO's names (the core's writer takes the
# same: _core.EXR_COMPRESSIONS, checked equal in tests). Lossless: none rle
# zips zip piz (and b44/b44a on float channels); pxr24 rounds float to 24
# bits; dwaa/dwab are lossy.
EXR_COMPRESSIONS = ("none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab")
COMPRESSION_ATTR = "driver:parameters:OpenEXR:compression"  # husk's, on RenderProducts
# How a footprint holding crossings or ends (paper section 5) is measured:
# by polygon areas (the default) or along its two axes with Jones-Perry
# weighting (the paper's 5.6 alternative; docs/grooves.md). The core's
# set_groove_settings takes the same tokens.
SECTION5_FOOTPRINTS = ("polygon", "segments")
SECTION5_ATTR = "furrow:section5Footprint"  # on RenderSettings, as furrow:pixelFilter
# groove:glossyDirections (section 6.3) and --glossy-directions: directions
# sampled per glossy facet portion or hit at a chain's first bounce; the
# core's set_groove_settings checks the same range.
MAX_GLOSSY_DIRECTIONS = 256

EXIT_CODES_HELP = ("Exit status: 0 success, 1 invalid arguments or scene data (one line "
                   "naming the file, prim, attribute or flag, the value and the allowed "
                   "range), 2 a file that cannot be read or written, 130 interrupted "
                   "(SIGINT), 143 terminated (SIGTERM).")


def show(value) -> str:
    """A number as users wrote it: integers in full, floats in %g form."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return repr(value)
    return str(value) if isinstance(value, int) else f"{value:g}"


def range_text(lo, hi, lo_open=False) -> str:
    """'[1, 65536]', '(0, inf)' ... the allowed range as an interval."""
    left = "(" if lo_open or lo == -math.inf else "["
    right = ")" if hi == math.inf else "]"
    return f"{left}{show(lo)}, {show(hi)}{right}"


def out_of_range(value, lo, hi, lo_open=False):
    """None when `value` is a finite number in [lo, hi] ((lo, hi] if lo_open),
    else the message saying why not."""
    inside = (value > lo if lo_open else value >= lo) and value <= hi
    if isinstance(value, float) and not math.isfinite(value):
        return f"{show(value)} is not a finite number; allowed range {range_text(lo, hi, lo_open)}"
    if not inside:
        return f"{show(value)} is outside the allowed range {range_text(lo, hi, lo_open)}"
    return None


def check(name: str, value, lo, hi, lo_open=False) -> None:
    """Raise FurrowError (exit 1) naming `name` when `value` is out of range:
    the library's own check of what the command line's types parse."""
    message = out_of_range(value, lo, hi, lo_open)
    if message:
        raise FurrowError(f"{name}: {message}")


def integer(lo: int, hi: int):
    """argparse type: an integer in [lo, hi]."""
    def parse(text: str) -> int:
        try:
            value = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"invalid int value: '{text}'") from None
        message = out_of_range(value, lo, hi)
        if message:
            raise argparse.ArgumentTypeError(message)
        return value
    parse.__name__ = "integer"
    return parse


def real(lo: float = -math.inf, hi: float = math.inf, lo_open: bool = False):
    """argparse type: a finite number in [lo, hi] ((lo, hi] if lo_open).
    NaN and infinities are never accepted: no flag means 'unbounded'."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"invalid float value: '{text}'") from None
        message = out_of_range(value, lo, hi, lo_open)
        if message:
            raise argparse.ArgumentTypeError(message)
        return value
    parse.__name__ = "number"
    return parse
