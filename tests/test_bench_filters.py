"""furrow bench filters: aliasing energy above the pixel Nyquist frequency
per pixel filter on figure 14's far rows, against a supersampled exact
reference, and the filters' render cost."""
import contextlib
import io
import json
import pathlib

import numpy as np
import pytest

from furrow import bench_filters
from furrow.cli import main

FIG14 = pathlib.Path(__file__).resolve().parents[1] / "stages" / "fig14.usda"


@pytest.mark.slow
def test_bench_writes_a_table_and_json(tmp_path):
    out = tmp_path / "f.json"
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        code = main(["bench", "filters", str(FIG14), "--res", "128", "72", "--supersample", "2",
                     "--rows", "12", "--threads", "2", "--out", str(out)])
    assert code == 0
    data = json.loads(out.read_text())
    rows = {r["filter"]: r for r in data["filters"]}
    assert set(rows) == {"box", "tent", "gaussian", "blackman-harris"}
    assert rows["box"]["alias_removed_vs_box"] == 0.0 and rows["box"]["cost_vs_box"] == 1.0
    for r in rows.values():
        for key in ("reference_energy_above_nyquist", "render_alias_energy",
                    "render_vs_reference_rel_rmse", "render_seconds"):
            assert np.isfinite(r[key]) and r[key] >= 0
    # The box lets the most energy above Nyquist through: its sinc's side lobes.
    assert all(rows["box"]["reference_energy_above_nyquist"] > r["reference_energy_above_nyquist"]
               for name, r in rows.items() if name != "box")
    assert len(text.getvalue().splitlines()) == 6


def test_filtered_reference_is_the_filter_integrated_over_fine_pixels():
    """A fine image that is one bright fine pixel: the filtered value at
    each boundary is that pixel's weight, and the weights sum to 1."""
    for name, width in (("box", 1.0), ("tent", 2.0), ("blackman-harris", 3.0)):
        w, n = bench_filters._cell_weights(name, width, 4)
        assert len(w) == 2 * n and abs(w.sum() - 1) < 1e-12
        fine = np.zeros((2 * n + 1, 2 * n + 1))
        fine[n, n] = 1.0
        got = bench_filters._filtered(fine, w, n)
        assert got.shape == (1, 1) and abs(got[0, 0] - w[n] * w[n]) < 1e-15
