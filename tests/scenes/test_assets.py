"""Acceptance on real studio assets (issue 11): every root stage in
../shared/assets (the USD Working Group's assets; see its README) renders
with `furrow render` exit 0 at 640x480, neither empty nor black nor blown
out. Each case is named by the asset and the features the assets README
says it exercises. Stages with a usdrecord screenshot are also compared by
coverage: the render's alpha against the screenshot's within 3% of the
pixels. Skipped when the assets are absent; new assets are picked up."""
import pathlib
import re

import numpy as np
import pytest
from pxr import Sdf, Usd, UsdGeom, UsdUtils

import furrow.render as furrow_render
import sys
sys.path.insert(0, str(pathlib.Path(__file__).parent))  # pngread
from furrow.cli import main

ASSETS = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "assets"
USD_SUFFIXES = (".usd", ".usda", ".usdc", ".usdz")
pytestmark = pytest.mark.skipif(not ASSETS.is_dir(), reason="../shared/assets is absent")


def _root_stages():
    """Layers no other layer composes (sublayers, references, payloads),
    plus those an asset README names as a file to open."""
    if not ASSETS.is_dir():
        return []
    files = sorted(p.resolve() for p in ASSETS.rglob("*") if p.suffix in USD_SUFFIXES)
    used = set()
    for f in files:
        layers, _, _ = UsdUtils.ComputeAllDependencies(str(f))
        used |= {pathlib.Path(layer.realPath).resolve() for layer in layers
                 if layer.realPath and pathlib.Path(layer.realPath).resolve() != f}
    named = set()
    for readme in ASSETS.rglob("README.md"):
        for name in re.findall(r"File: `([^`]+)`", readme.read_text(errors="replace")):
            named.add((readme.parent / name).resolve())
    return [f for f in files if f not in used or f in named]


def _features(stage_path: pathlib.Path) -> str:
    """The assets README's description of the folder holding the stage."""
    table = (ASSETS / "README.md").read_text(errors="replace")
    rel = stage_path.relative_to(ASSETS.resolve()).as_posix()
    best = ""
    for folder, what in re.findall(r"^\| ([\w/., -]+?) \| (.+?) \|$", table, re.M):
        for f in folder.split(","):
            f = f.strip()
            if f and rel.startswith(f.strip()) and len(f) > len(best.split("|")[0]):
                best = f"{f}|{what}"
    return best.split("|", 1)[1] if best else "a stage nobody described"


STAGES = _root_stages()


def _render(args, monkeypatch):
    """furrow's command line in-process: (exit status, RenderOutcome)."""
    outcomes = []
    real = furrow_render.render

    def keep(req):
        outcomes.append(real(req))
        return outcomes[-1]
    monkeypatch.setattr(furrow_render, "render", keep)
    status = main(["render", *map(str, args)])
    return status, outcomes[-1] if outcomes else None


@pytest.mark.parametrize("stage", STAGES, ids=[str(s.relative_to(ASSETS.resolve()))
                                               for s in STAGES])
def test_asset_renders_neither_empty_black_nor_blown_out(stage, tmp_path, monkeypatch):
    features = _features(stage)
    status, outcome = _render([stage, "-o", tmp_path / "o.exr", "--res", 640, 480], monkeypatch)
    assert status == 0, f"{stage.name} ({features}): furrow render exit {status}"
    img = outcome.image
    covered = img[..., 3] > 0.5
    # Some cameras see little: animated_cube_translation's 218 mm lens shows
    # its unit cube from 1129 units away, 16 pixels.
    assert covered.sum() >= 10, f"{stage.name} ({features}): empty image"
    rgb = img[..., :3][covered]
    assert rgb.mean() > 0.01, f"{stage.name} ({features}): black ({rgb.mean():.4f})"
    lum = rgb @ np.array([0.2126, 0.7152, 0.0722])
    assert (lum >= 1.0).mean() < 0.5, f"{stage.name} ({features}): blown out"


def _screenshot_cases():
    cases = []
    for stage in STAGES:
        for shot in (stage.parent / "screenshots").glob(f"{stage.stem}_usdrecord_*.png"):
            cases.append((stage, shot))
    return cases


SHOTS = _screenshot_cases()


def _subdivided(stage) -> bool:
    return any(p.IsA(UsdGeom.Mesh) and UsdGeom.Mesh(p).GetSubdivisionSchemeAttr().Get() in
               ("catmullClark", "loop") for p in stage.Traverse())


@pytest.mark.parametrize("stage,shot", SHOTS, ids=[s.name for s, _ in SHOTS])
def test_coverage_matches_the_usdrecord_screenshot(stage, shot, tmp_path, monkeypatch):
    """usdrecord renders through its framing camera unless told a camera
    (it looks for one named main_cam), so the stage's cameras are
    deactivated in a layer over it. Storm at usdrecord's default complexity
    draws subdivision surfaces as their cage; furrow draws the limit
    surface, so stages with subdivided meshes are not compared."""
    from pngread import read_png
    opened = Usd.Stage.Open(str(stage))
    if _subdivided(opened):
        pytest.skip("Storm's screenshot shows the subdivision cage, furrow the limit surface")
    over = Sdf.Layer.CreateNew(str(tmp_path / "over.usda"))
    over.subLayerPaths.append(str(stage))
    for prim in opened.Traverse():
        if prim.IsA(UsdGeom.Camera):
            Sdf.CreatePrimInLayer(over, prim.GetPath()).active = False
    over.Save()
    ref = read_png(shot)
    h, w = ref.shape[:2]
    status, outcome = _render([tmp_path / "over.usda", "-o", tmp_path / "o.exr",
                               "--res", w, h], monkeypatch)
    assert status == 0
    ours = outcome.image[..., 3] > 0.5
    theirs = ref[..., 3] > 127
    assert (ours != theirs).mean() < 0.03
