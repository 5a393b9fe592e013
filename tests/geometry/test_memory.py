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
    and its grid entry (2 B: a surface of fewer than 65536 pieces lists
    them in 16 bits). What all paths share (profile, curve type, unit
    scales) is stored once; per-path profiles cost 4 B a path, varying
    scales 4 B a vertex."""
    paths = [np.array([(x, 0.0), (x, 1.0)]) for x in np.linspace(0.01, 0.99, count)]
    one = _groove_bytes(paths[:1])
    many = _groove_bytes(paths)
    assert (many - one) / (count - 1) == pytest.approx(16 + 4 + 2, abs=0.5)
    scaled = _groove_bytes(paths, scales=np.linspace(0.5, 1.0, 2 * count))
    assert scaled - many == 4 * (2 * count - 1)
    two_profiles = _groove_bytes(paths, profiles=np.arange(count, dtype=np.int32) % 2)
    assert two_profiles - many == 4 * (count - 1)


def _lone_path_found(count):
    """count - 1 paths side by side in u < 0.5 and the last one alone at u
    = 0.9, in its own grid cell: whether a footprint over it finds exactly
    that groove (its piece id is 2 (count - 1), past 16 bits for count >
    32768), and the surface's bytes."""
    paths = [np.array([(x, 0.0), (x, 1.0)]) for x in np.linspace(0.01, 0.45, count - 1)]
    paths.append(np.array([(0.9, 0.0), (0.9, 1.0)]))
    scene = _core.Scene()
    prof = np.array([(-0.01, 0.0), (0.0, -0.01), (0.01, 0.0)])
    pts = np.concatenate(paths)
    idx = _core.add_groove_surface(
        scene, prof, np.array([3], np.int32), np.full(2, -1, np.int32), pts,
        np.full(count, 2, np.int32), np.zeros(count, np.int32), np.ones(len(pts)),
        np.zeros(count, np.int32), np.zeros(count, np.int32), grid=(64, 1))
    r = _core.evaluate_footprint(scene, idx, [0.9, 0.5], [0.001, 0.0], [0.0, 0.001],
                                 [0.0, 0.0, 1.0], [])
    return (r is not None and r["grooves_found"] == 1), _core.groove_surface_bytes(scene, idx)


@pytest.mark.parametrize("count", [1000, 40000])
def test_grid_entries_name_every_piece_in_16_or_32_bits(count):
    """The grid lists pieces in 16 bits where every id fits, else in 32
    (chosen per surface): either way a lookup finds the right piece."""
    found, _ = _lone_path_found(count)
    assert found


def test_a_surface_of_more_than_65536_pieces_keeps_32_bit_entries():
    """Past 16 bits of piece ids a straight path costs 24 B again (its grid
    entry 4 B): the entries are exact, never truncated."""
    _, fewer = _lone_path_found(34000)
    _, more = _lone_path_found(40000)
    assert (more - fewer) / 6000 == pytest.approx(16 + 4 + 4, abs=0.01)
