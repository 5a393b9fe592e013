"""The codeless schema: plugin/ is generated from schemas/schema.usda, the
types register with USD, and every property documents itself."""
import os
import pathlib
import subprocess
import sys

import pytest
from pxr import Usd

from furrow.schemagen import generate

REPO = pathlib.Path(__file__).resolve().parents[1]
TYPES = ["GrooveProfile", "GrooveSet", "GrooveSurfaceAPI", "GrooveRenderSettingsAPI"]


def test_plugin_is_up_to_date_with_the_schema(tmp_path):
    generate(REPO / "schemas" / "schema.usda", tmp_path)
    for name in ("plugInfo.json", "generatedSchema.usda"):
        assert (tmp_path / name).read_text() == (REPO / "plugin" / name).read_text(), (
            f"plugin/{name} is stale: run `make schema` and commit plugin/")


def test_plugin_paths_work_wherever_the_folder_is():
    info = (REPO / "plugin" / "plugInfo.json").read_text()
    assert '"Root": "."' in info and '"ResourcePath": "."' in info
    assert "@PLUG_INFO" not in info


@pytest.mark.parametrize("name", TYPES)
def test_every_property_has_documentation(name):
    reg = Usd.SchemaRegistry()
    defn = (reg.FindConcretePrimDefinition(name) if not name.endswith("API")
            else reg.FindAppliedAPIPrimDefinition(name))
    assert defn is not None, name
    own = [p for p in defn.GetPropertyNames()
           if name.endswith("API") or p in ("points", "materials", "facetMaterialIndices",
                                            "curveVertexCounts", "type", "wrap", "profiles",
                                            "profileIndices", "scales")]
    assert own
    for prop in own:
        doc = defn.GetPropertyDocumentation(prop)
        assert doc and len(doc) > 20, f"{name}.{prop} lacks a doc string"


def test_pxr_plugin_path_makes_types_visible_without_furrow(tmp_path):
    code = ("from pxr import Usd; s = Usd.Stage.CreateInMemory(); "
            "p = s.DefinePrim('/P', 'GrooveProfile'); m = s.DefinePrim('/M', 'Mesh'); "
            "m.ApplyAPI('GrooveSurfaceAPI'); "
            "print(p.IsA(Usd.Typed), m.HasAPI('GrooveSurfaceAPI'), "
            "m.GetAttribute('groove:uvPrimvar').Get())")
    env = dict(os.environ, PXR_PLUGINPATH_NAME=str(REPO / "plugin"))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         cwd=tmp_path)
    assert out.stdout.split() == ["True", "True", "st"], out.stderr


def test_installed_package_ships_the_plugin():
    import furrow
    assert (furrow.PLUGIN_DIR / "plugInfo.json").is_file()
    assert (furrow.PLUGIN_DIR / "generatedSchema.usda").is_file()
