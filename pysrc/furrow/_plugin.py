"""Locate and register the codeless schema plugin (plugInfo.json)."""
import pathlib

from pxr import Plug

_HERE = pathlib.Path(__file__).resolve().parent
# Installed wheel: furrow/plugin. Source tree (PYTHONPATH=pysrc): <repo>/plugin.
_CANDIDATES = (_HERE / "plugin", _HERE.parent.parent / "plugin")
PLUGIN_DIR = next((p for p in _CANDIDATES if (p / "plugInfo.json").is_file()), None)


def register_plugin() -> None:
    """Register the furrow plugin once; later calls are no-ops."""
    if PLUGIN_DIR is None:
        raise ImportError(
            "furrow: schema plugin not found (looked in "
            + ", ".join(str(p) for p in _CANDIDATES) + ")"
        )
    if Plug.Registry().GetPluginWithName("furrow") is None:
        Plug.Registry().RegisterPlugins([str(PLUGIN_DIR)])
