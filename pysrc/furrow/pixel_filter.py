"""The pixel reconstruction filter of a render: its names, default widths
and the parsing of `--filter NAME[:WIDTH]` and of the RenderSettings
attributes furrow:pixelFilter / furrow:pixelFilterWidth
(docs/conventions.md). The render core checks the same values again
(bindings/bind_filter.cpp)."""
import math

from .contract import range_text

# name -> default width in pixels (core/pixel_filter.cpp defaultFilterWidth)
FILTERS = {"box": 1.0, "tent": 2.0, "gaussian": 2.0, "blackman-harris": 3.0}
MAX_WIDTH = 16.0  # pixels (bindings.h kMaxFilterWidth)
WIDTH_RANGE = range_text(0, MAX_WIDTH, lo_open=True)
FILTER_ATTR, WIDTH_ATTR = "furrow:pixelFilter", "furrow:pixelFilterWidth"


def filter_problem(name, width) -> str:
    """Why (name, width) is not a pixel filter ('' when it is); width 0 or
    None means the filter's default."""
    if name not in FILTERS:
        return f"'{name}' is not one of {', '.join(FILTERS)}"
    if width is None or width == 0:
        return ""
    if not (isinstance(width, (int, float)) and math.isfinite(width) and 0 < width <= MAX_WIDTH):
        return f"width {width!r} is not in {WIDTH_RANGE} pixels"
    return ""


def parse_filter(text: str) -> tuple:
    """'tent' -> ('tent', 2.0), 'gaussian:3' -> ('gaussian', 3.0); ValueError
    with the reason otherwise."""
    name, sep, width_text = text.strip().partition(":")
    width = FILTERS.get(name)
    if sep:
        try:
            width = float(width_text)
        except ValueError:
            raise ValueError(f"width '{width_text}' is not a number") from None
        if width == 0:
            raise ValueError(f"width 0 is not in {WIDTH_RANGE} pixels")
    problem = filter_problem(name, width)
    if problem:
        raise ValueError(problem)
    return name, float(width)


def settings_filter(prim) -> tuple:
    """(name, width) from a RenderSettings prim's furrow attributes (box,
    its default width when unauthored); validated beforehand by
    furrow:RenderSettingsPixelFilter."""
    name_attr = prim.GetAttribute(FILTER_ATTR) if prim else None
    width_attr = prim.GetAttribute(WIDTH_ATTR) if prim else None
    name = (name_attr.Get() if name_attr else None) or "box"
    width = width_attr.Get() if width_attr else None
    return str(name), float(width) if width else FILTERS.get(str(name), 1.0)
