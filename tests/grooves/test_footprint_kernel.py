"""The per-footprint kernel through the bindings: finding grooves (4.1),
reversed tangents on the unified cross-section (4.2), ends, ratios."""
import numpy as np
import pytest

from furrow import _core, patterns

E_TILT = [np.sin(0.6), 0.0, np.cos(0.6)]
LIGHT = [[-0.4, 0.0, 0.9165]]


def surface(paths, profile, periodic=False, repeat=False, scales=None):
    scene = _core.Scene()
    prof = np.asarray(profile, float)
    counts = [len(p) for p in paths]
    pts = np.concatenate([np.asarray(p, float) for p in paths])
    _core.add_groove_surface(
        scene, prof, [len(prof)], np.full(len(prof) - 1, -1, np.int32), pts, counts,
        np.zeros(len(paths), np.int32), np.ones(len(pts)) if scales is None else scales,
        np.zeros(len(paths), np.int32), np.full(len(paths), int(periodic), np.int32),
        repeat=repeat)
    return scene


def evaluate(scene, F, half=0.01, E=E_TILT, lights=LIGHT):
    return _core.evaluate_footprint(scene, 0, F, [half, 0.0], [0.0, half], E, lights)


V = patterns.v_profile(0.02, 0.01)


def test_footprint_far_from_every_groove_finds_none():
    scene = surface([[(0.5, 0.0), (0.5, 1.0)]], V)
    assert evaluate(scene, [0.2, 0.5]) is None


def test_ratios_cover_the_footprint_once():
    scene = surface([[(0.5, 0.0), (0.5, 1.0)], [(0.53, 0.0), (0.53, 1.0)]], V)
    r = evaluate(scene, [0.515, 0.5], half=0.03, lights=[])
    assert r["r_view"].sum() == pytest.approx(1.0, abs=1e-12)
    assert r["ground"].any() and not r["ground"].all()


def test_reversed_path_direction_gives_the_same_surface():
    prof = patterns.asymmetric_profile(0.02, 0.01)
    fwd = surface([[(0.5, 0.0), (0.5, 1.0)]], prof)
    # Reversing the path flips B, so the mirrored profile is the same surface.
    mirrored = np.column_stack([-prof[::-1, 0], prof[::-1, 1]])
    rev = surface([[(0.5, 1.0), (0.5, 0.0)]], mirrored)
    a, b = evaluate(fwd, [0.503, 0.5]), evaluate(rev, [0.503, 0.5])
    key = lambda r: sorted(zip(np.round(r["normal"], 9).tolist(), np.round(r["r_lit"][:, 0], 12)))
    assert key(a) == key(b)


def test_footprint_beyond_a_path_end_is_not_in_the_groove():
    scene = surface([[(0.5, 0.2), (0.5, 0.8)]], V)
    assert evaluate(scene, [0.5, 0.5]) is not None
    assert evaluate(scene, [0.5, 0.85]) is None
    assert evaluate(scene, [0.5, 0.15]) is None
    closed = surface([[(0.4, 0.4), (0.6, 0.4), (0.6, 0.6), (0.4, 0.6)]], V, periodic=True)
    assert evaluate(closed, [0.5, 0.4]) is not None  # the closing edge carries a groove


def test_repeat_wraps_the_grid_and_the_paths():
    scene = surface([[(0.02, 0.0), (0.02, 1.0)]], V, repeat=True)
    here = evaluate(scene, [0.02, 0.5])
    there = evaluate(scene, [1.02, 7.5])
    assert there is not None
    for r in (here, there):
        r["by_ground"] = [r["r_lit"][r["ground"] == g].sum() for g in (True, False)]
    assert np.allclose(here["by_ground"], there["by_ground"], atol=1e-9)


def test_scale_perturbation_is_interpolated_at_the_nearest_point():
    # Scale 0 at v = 0 grows to 2 at v = 1: half-way the groove is V at scale 1.
    scene = surface([[(0.5, 0.0), (0.5, 1.0)]], V, scales=[0.0, 2.0])
    ref = surface([[(0.5, 0.0), (0.5, 1.0)]], V)
    a, b = evaluate(scene, [0.505, 0.5], half=0.001), evaluate(ref, [0.505, 0.5], half=0.001)
    assert np.allclose(sorted(a["r_view"]), sorted(b["r_view"]), atol=1e-6)
