"""furrow bench reference: grooves at 1 spp vs the geometry method on whole
stages, seen four ways (issue 9, acceptance 1), in layers over the stage."""
import hashlib
import json
import pathlib
import subprocess
import sys

import pytest

STAGE = pathlib.Path(__file__).resolve().parents[1] / "stages" / "fig16.usda"


def _bench(*args):
    return subprocess.run([sys.executable, "-m", "furrow.cli", "bench", "reference", *args],
                          capture_output=True, text=True)


def test_four_views_measured_and_the_stage_untouched(tmp_path):
    before = hashlib.sha256(STAGE.read_bytes()).hexdigest()
    out = tmp_path / "r.json"
    r = _bench(str(STAGE), "--res", "48", "27", "--reference-spp", "16", "--out", str(out))
    assert r.returncode == 0, r.stderr
    rows = json.loads(out.read_text())["rows"]
    assert [row["variant"] for row in rows] == ["stage", "ortho", "grazing-view",
                                                "grazing-light"]
    for row in rows:  # each view sees the grooved floor, on the section-5 path
        assert 0 < row["relative_rmse"] < 0.5 and row["section5_footprints"] > 0
    assert "worst:" in r.stdout and "grazing-view" in r.stdout
    assert hashlib.sha256(STAGE.read_bytes()).hexdigest() == before


@pytest.mark.parametrize("args, says", [
    (["--variants", "sideways"], "unknown sideways"),
    (["--reference-spp", "0"], "must be positive"),
])
def test_bad_options_get_one_line(args, says):
    r = _bench(str(STAGE), *args)
    assert r.returncode == 1 and says in r.stderr and "Traceback" not in r.stderr


def test_a_stage_without_grooves_is_refused(tmp_path):
    plain = tmp_path / "plain.usda"
    plain.write_text('#usda 1.0\ndef Mesh "M" {}\n')
    r = _bench(str(plain), "--variants", "ortho")
    assert r.returncode == 1 and "GrooveSurfaceAPI" in r.stderr and "Traceback" not in r.stderr


def test_interior_error_leaves_the_outline_out():
    """Pixels partly covered, or next to one, are not the interior."""
    import numpy as np
    from furrow.bench_reference import interior_error
    ref = np.zeros((8, 8, 4), np.float32)
    ref[1:7, 1:7] = (1.0, 1.0, 1.0, 1.0)
    img = ref.copy()
    img[1, 1:7, :3] = 5.0  # the outline row, wrong
    assert interior_error(img, ref) == 0.0
    img[3, 3, :3] = 2.0  # an interior pixel, wrong by 1 of 1
    assert interior_error(img, ref) == np.sqrt(1 / 16)


def test_a_missing_stage_is_unreadable(tmp_path):
    r = _bench(str(tmp_path / "nope.usda"), "--variants", "ortho")
    assert r.returncode == 2 and "no such file" in r.stderr and "Traceback" not in r.stderr
