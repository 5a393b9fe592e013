"""The example stages: up to date with their builder, valid, and they render."""
import pathlib

import numpy as np
import pytest

from furrow.examples.stages import BUILDERS, build_all
from furrow.render import RenderRequest, render
from furrow.validation import validate_file

STAGES = pathlib.Path(__file__).resolve().parents[1] / "stages"


def test_stages_are_up_to_date_with_their_builder(tmp_path):
    for built in build_all(tmp_path):
        committed = STAGES / built.name
        assert committed.read_text() == built.read_text(), (
            f"stages/{built.name} is stale: run `make stages` and commit it")


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_stage_validates_and_renders(name):
    path = STAGES / f"{name}.usda"
    assert [i for i in validate_file(str(path)) if i.severity == "error"] == []
    out = render(RenderRequest(stage=str(path), outputs=[], resolution=(64, 40)))
    img = out.image
    assert np.isfinite(img).all() and img[..., 3].max() == 1.0
    assert out.stats["counters"]["footprints_with_grooves"] > 0, "the stage shows grooves"
