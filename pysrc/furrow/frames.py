"""Frame ranges and frame tokens in output names (husk / Houdini style).

Ranges: "12", "1-240", "1-240x2" (every second frame), "1.5" and lists of
these separated by commas ("1-10,20,30-40x5"). Frames are USD time codes.

Tokens: "$F" is the frame number, "$F4" the frame zero-padded to 4 digits,
"####" (any run of #) padded to the run's length. A fractional frame keeps
its fraction after the padded integer part ("$F4" of 12.5 is "0012.5").
"""
import math
import re

from .errors import FurrowError

_RANGE = re.compile(r"^\s*(-?[\d.]+)\s*(?:-\s*(-?[\d.]+)\s*(?:x\s*([\d.]+))?)?\s*$")
_TOKEN = re.compile(r"\$F(\d*)|(#+)")
MAX_FRAMES = 1_000_000  # a typo such as "1-1e9" must not allocate forever


def _number(text, spec):
    try:
        value = float(text)
    except ValueError:
        raise FurrowError(f"--frames: '{spec}' is not a frame range (e.g. 1-240x2)") from None
    if not math.isfinite(value):
        raise FurrowError(f"--frames: '{spec}' is not finite")
    return value


def parse_frames(text: str) -> list:
    """'1-5x2,10' -> [1.0, 3.0, 5.0, 10.0]; order kept, duplicates dropped."""
    frames = []
    for item in text.split(","):
        m = _RANGE.match(item)
        if not m:
            raise FurrowError(f"--frames: '{item.strip()}' is not a frame range (e.g. 1-240x2)")
        start = _number(m.group(1), item)
        end = _number(m.group(2), item) if m.group(2) else start
        step = _number(m.group(3), item) if m.group(3) else 1.0
        if end < start or not step > 0:
            raise FurrowError(f"--frames: '{item.strip()}' needs start <= end and a step > 0")
        count = int(math.floor((end - start) / step + 1e-9)) + 1
        if len(frames) + count > MAX_FRAMES:
            raise FurrowError(f"--frames: more than {MAX_FRAMES} frames")
        # start + i * step, not a running sum: no drift over long ranges
        frames.extend(start + i * step for i in range(count))
    seen = set()
    return [f for f in frames if not (f in seen or seen.add(f))]


def has_frame_token(name: str) -> bool:
    return bool(_TOKEN.search(name))


def _frame_text(frame: float, width: int) -> str:
    whole = math.floor(frame)
    sign, digits = ("-" if whole < 0 else ""), str(abs(int(whole))).zfill(width)
    fraction = frame - whole
    tail = f"{fraction:.6f}".rstrip("0")[1:] if fraction else ""
    return sign + digits + tail


def expand_frame_tokens(name: str, frame: float) -> str:
    """Replace $F, $Fn and #### in an output name with the frame number."""
    def repl(m):
        width = len(m.group(2)) if m.group(2) else int(m.group(1) or 0)
        return _frame_text(frame, width)
    return _TOKEN.sub(repl, name)
