"""The geometry builder's output arrays on the three cases of the cost table
in docs/geometry.md (figure 14, 5,265 parallel V grooves, the 448 x 448
tiled floor), saved from one build and compared with another: a change to
the builder that must not move a triangle is checked by

    .venv/bin/python tests/geometry/builder_outputs.py save DIR      # old build
    .venv/bin/python tests/geometry/builder_outputs.py compare DIR   # new build

(a case name or more after DIR picks cases: fig14 parallel floor). Every
facet gets a material id of its own and the ground one more, so the
triangle materials compared are the facet ids; points, indices and normals
are compared bit for bit. Each case prints its triangles, the build's
seconds and peak_bytes a triangle. Not a test: the floor takes 10-30 s."""
import dataclasses
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

import furrow.geometry as G
from furrow import patterns as P
from furrow.render import RenderRequest, render

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from surfaces import grooves, plane_mesh  # noqa: E402

FURROW = pathlib.Path(sys.executable).with_name("furrow")


def _stage_input(stage):
    """The (mesh, groove data) the geometry method hands the builder."""
    seen = []
    build = G.build_groove_geometry

    def record(mesh, gdata, *args, **kwargs):
        seen.append((mesh, gdata))
        return build(mesh, gdata, *args, **kwargs)

    G.build_groove_geometry = record
    try:
        render(RenderRequest(stage=str(stage), outputs=[], resolution=(8, 8), method="geometry",
                             threads=1))
    finally:
        G.build_groove_geometry = build
    assert len(seen) == 1, f"{stage}: {len(seen)} grooved meshes"
    return seen[0]


def _parallel(tmp):
    """5,265 parallel V grooves (width 1e-4, depth 5e-5 UV) on the unit plane."""
    from furrow.examples.scenekit import (bind, distant_light, new_stage, ortho_camera, plane,
                                          preview_material)
    stage = new_stage(str(tmp / "base.usda"))
    mesh = plane(stage, size=1.0)
    bind(mesh, preview_material(stage, "/World/M", diffuseColor=(0.6, 0.5, 0.4), roughness=0.3))
    ortho_camera(stage, aperture=20.0)
    distant_light(stage, elevation_deg=40.0, azimuth_deg=30.0)
    stage.Save()
    subprocess.run([str(FURROW), "author", "parallel", str(tmp / "base.usda"), "-o",
                    str(tmp / "parallel.usda"), "--count", "5265", "--profile", "v",
                    "--width", "1e-4", "--depth", "5e-5"], check=True, capture_output=True)
    return _stage_input(tmp / "parallel.usda")


CASES = {
    "fig14": lambda tmp: _stage_input(HERE.parents[1] / "stages" / "fig14.usda"),
    "parallel": _parallel,
    "floor": lambda tmp: (plane_mesh(), grooves(P.tiles(448, 448).paths,
                                                [P.v_profile(0.001, 0.0005)])),
}


def main(mode, folder, names):
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    differ = False
    for name in names or list(CASES):
        with tempfile.TemporaryDirectory() as tmp:
            mesh, g = CASES[name](pathlib.Path(tmp))
        n = len(g.facet_materials)
        g = dataclasses.replace(g, facet_materials=np.arange(n, dtype=np.int32),
                                surface_material=n)
        geo = G.build_groove_geometry(mesh, g, 1e-3)
        arrays = dict(points=geo.points, indices=geo.indices,
                      facets=geo.triangle_materials, normals=geo.normals)
        i = geo.info
        line = (f"{name}: {i['triangles']} triangles, {i['build_seconds']:.3f} s, "
                f"peak {i['peak_bytes'] / max(1, i['triangles']):.0f} bytes a triangle")
        path = folder / f"{name}.npz"
        if mode == "save":
            np.savez(path, **arrays)
            print(line, "(saved)")
        else:
            ref = np.load(path)
            moved = [k for k, v in arrays.items() if not np.array_equal(ref[k], v)]
            differ |= bool(moved)
            print(line, f"DIFFERENT: {', '.join(moved)}" if moved else "identical")
    return 1 if differ else 0


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in ("save", "compare") or \
            any(n not in CASES for n in sys.argv[3:]):
        sys.exit(f"usage: builder_outputs.py save|compare DIR [{'|'.join(CASES)}]...")
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3:]))
