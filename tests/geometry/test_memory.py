"""Memory accounting (--stats memory_bytes): the groove representation
against the same grooves built as triangles (issue 4, acceptance 3; the
paper's Table 1 reports 41x for its figure-14 plane)."""
import pathlib

import numpy as np
import pytest

from furrow import _core
from furrow.render import RenderRequest, render

FIG14 = pathlib.Path(__file__).resolve().parents[2] / "stages" / "fig14.usda"


def _memory_bytes(method, tmp_path):
    out = render(RenderRequest(stage=str(FIG14), outputs=[str(tmp_path / f"{method}.exr")],
                               resolution=(16, 9), method=method, threads=1))
    return out.stats["memory_bytes"]


def test_fig14_memory_gain_is_at_least_40x(tmp_path):
    grooves, geometry = _memory_bytes("grooves", tmp_path), _memory_bytes("geometry", tmp_path)
    assert grooves["grooves"] > 0 and geometry["grooves"] == 0
    gain = sum(geometry.values()) / sum(grooves.values())
    assert gain >= 40, (grooves, geometry)


def _groove_bytes(paths, scales=None, profiles=None):
    scene = _core.Scene()
    prof = np.array([(-0.01, 0.0), (0.0, -0.01), (0.01, 0.0)])
    pts = np.concatenate(paths)
    idx = _core.add_groove_surface(
        scene, np.concatenate([prof, prof]), np.array([3, 3], np.int32),
        np.full(4, -1, np.int32), pts, np.array([len(p) for p in paths], np.int32),
        np.zeros(len(paths), np.int32) if profiles is None else profiles,
        np.ones(len(pts)) if scales is None else scales, np.zeros(len(paths), np.int32),
        np.zeros(len(paths), np.int32), grid=(64, 1))
    return _core.groove_surface_bytes(scene, idx)


@pytest.mark.parametrize("count", [100, 1000])
def test_a_straight_path_costs_what_its_vertices_cost(count):
    """Per straight path: two float32 vertices (16 B), its CSR offset (4 B)
    and its grid entry (4 B). What all paths share (profile, curve type,
    unit scales) is stored once; per-path profiles cost 4 B a path, varying
    scales 4 B a vertex."""
    paths = [np.array([(x, 0.0), (x, 1.0)]) for x in np.linspace(0.01, 0.99, count)]
    one = _groove_bytes(paths[:1])
    many = _groove_bytes(paths)
    assert (many - one) / (count - 1) == pytest.approx(16 + 4 + 4, abs=0.5)
    scaled = _groove_bytes(paths, scales=np.linspace(0.5, 1.0, 2 * count))
    assert scaled - many == 4 * (2 * count - 1)
    two_profiles = _groove_bytes(paths, profiles=np.arange(count, dtype=np.int32) % 2)
    assert two_profiles - many == 4 * (count - 1)
