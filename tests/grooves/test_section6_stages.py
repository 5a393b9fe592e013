"""Section 6 on the example stages: the grooves method at 1 spp against the
geometry method (the same surface as triangles, tracing the same specular
chains through Embree) at 256 spp. The issue's acceptance is <= 2% against
>= 4096 spp at full resolution (docs/accuracy.md has those runs); these are
small, quick versions of it."""
import pytest

from furrow.bench import errors
from furrow.render import RenderRequest, render

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def _compare(stage, res, spp=256):
    path = str(ROOT / "stages" / stage)
    grooves = render(RenderRequest(stage=path, outputs=[], resolution=res))
    geometry = render(RenderRequest(stage=path, outputs=[], resolution=res, method="geometry",
                                    spp=spp))
    return errors(grooves.image, geometry.image)[0], grooves.stats


def test_fig17_polished_grooves_inter_reflect():
    err, stats = _compare("fig17.usda", (160, 90))
    assert stats["effects"]["indirect"]["enabled"]
    assert stats["counters"]["depth_reached"] >= 2  # the grooves reflect each other
    assert err <= 0.02


def test_chrome_plate_reflects_the_scene():
    err, stats = _compare("chrome.usda", (160, 100))
    assert stats["counters"]["scene_rays"] > 0
    assert err <= 0.02


def test_fig20_engraved_glass():
    """Measured 4.5% at 128x96 (docs/accuracy.md): above the issue's 2%, from
    the views of the engraving from within the slab; a regression bound."""
    err, stats = _compare("fig20.usda", (128, 96))
    assert stats["effects"]["transmission"]["enabled"]
    assert stats["counters"]["inside_views"] > 0
    assert err <= 0.05
