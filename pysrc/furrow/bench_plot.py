"""Log-log line plots of the benchmarks (error against seconds), drawn by
matplotlib and published atomically as PNG (outputs.OutputSet).

matplotlib is imported only when a plot is drawn (the renderer never needs
it) and is driven through its Agg canvas directly, not pyplot: no display,
no GUI backend, and no change to the backend of a process that imported
furrow (a notebook keeps its own)."""
import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

from .outputs import OutputSet

DPI = 100  # figure inches x DPI = the PNG's pixels (no tight bounding box)


@dataclass
class Series:
    """One curve: points (x, y), drawn with markers; points with a
    non-finite or non-positive coordinate cannot be on log axes and are
    left out. dashed: a dashed line; color_of: drawn in the colour of the
    series with that label (a variant of it), else the next colour."""
    label: str
    points: Sequence[Tuple[float, float]]
    dashed: bool = False
    color_of: Optional[str] = None


def _series(s) -> Series:
    return s if isinstance(s, Series) else Series(*s)


def _plottable(points):
    pts = ((float(x), float(y)) for x, y in points)
    return sorted((x, y) for x, y in pts if math.isfinite(x) and math.isfinite(y) and x > 0 and y > 0)


def loglog_figure(series, xlabel, ylabel, title="", width=1100, height=650):
    """A matplotlib Figure of width x height pixels: log-log axes, one line
    with markers per series (Series or (label, points) tuples), the legend
    right of the axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width / DPI, height / DPI), dpi=DPI)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.09, 0.11, 0.6, 0.8))
    ax.set_xscale("log")
    ax.set_yscale("log")
    colors, markers = [f"C{i}" for i in range(10)], "osD^v<>pX*"
    style_of = {}  # label -> (colour, marker)
    for s in map(_series, series):
        style = style_of.get(s.color_of)
        if style is None:
            n = len(set(style_of.values()))
            style = (colors[n % len(colors)], markers[n % len(markers)])
        style_of.setdefault(s.label, style)
        pts = _plottable(s.points)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=style[0], marker=style[1],
                linestyle="--" if s.dashed else "-", markersize=5, label=s.label)
    ax.grid(True, which="major", color="0.8")
    ax.grid(True, which="minor", color="0.93")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize="small")
    return fig


def loglog_plot(path, series, xlabel, ylabel, title="", width=1100, height=650):
    """Draw loglog_figure(...) and write it to `path` (.png) atomically."""
    fig = loglog_figure(series, xlabel, ylabel, title, width, height)
    with OutputSet({path: {".png"}}) as out:
        fig.savefig(out.temporary(path), format="png", dpi=DPI)
        out.publish()
