"""furrow.bench_plot: matplotlib log-log plots written atomically as PNG."""
import math
import os

import numpy as np
import pytest

from furrow.bench_plot import Series, loglog_figure, loglog_plot
from furrow.errors import FurrowError

SERIES = [("grooves", [(0.01, 0.02), (0.04, 0.01)]),
          Series("geometry", [(0.1, 0.3), (0.4, 0.1), (1.6, 0.03)]),
          Series("geometry + build", [(0.2, 0.3), (0.5, 0.1), (1.7, 0.03)], dashed=True,
                 color_of="geometry")]


def _legend(fig):
    return [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


def test_the_png_has_the_asked_size_and_nothing_else_is_left(tmp_path):
    from matplotlib.image import imread
    path = tmp_path / "plot.png"
    loglog_plot(path, SERIES, "render seconds", "relative RMSE", "a title", 640, 400)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    img = imread(path)
    assert img.shape[:2] == (400, 640)
    assert img[..., :3].std() > 0  # something is drawn
    assert os.listdir(tmp_path) == ["plot.png"]  # the temporary is renamed, not left


def test_log_axes_every_legend_and_variants_share_a_colour():
    fig = loglog_figure(SERIES, "render seconds", "relative RMSE", "t")
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert _legend(fig) == ["grooves", "geometry", "geometry + build"]
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    assert lines["geometry + build"].get_color() == lines["geometry"].get_color()
    assert lines["geometry"].get_color() != lines["grooves"].get_color()
    assert lines["geometry + build"].get_linestyle() == "--"
    assert lines["geometry"].get_linestyle() == "-"
    # points are drawn sorted by x, exactly as given
    assert np.array_equal(lines["geometry"].get_xdata(), [0.1, 0.4, 1.6])


def test_bad_values_are_left_out_without_crashing(tmp_path):
    series = [("nan and zero", [(float("nan"), 0.1), (0.0, 0.1), (0.1, 0.0), (0.2, math.inf),
                                (np.float32(0.25), np.float64(0.05))]),
              ("nothing plottable", [(0.0, 0.0)]), ("empty", [])]
    fig = loglog_figure(series, "x", "y")
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    assert list(lines["nan and zero"].get_xdata()) == [0.25]  # numpy scalars too
    assert len(lines["empty"].get_xdata()) == 0
    assert _legend(fig) == ["nan and zero", "nothing plottable", "empty"]
    loglog_plot(tmp_path / "bad.png", series, "x", "y")
    assert (tmp_path / "bad.png").stat().st_size > 0


def test_a_bad_output_path_is_one_clear_error(tmp_path):
    with pytest.raises(FurrowError, match="extension"):
        loglog_plot(tmp_path / "plot.jpg", SERIES, "x", "y")
    with pytest.raises(FurrowError, match="folder does not exist"):
        loglog_plot(tmp_path / "missing" / "plot.png", SERIES, "x", "y")
