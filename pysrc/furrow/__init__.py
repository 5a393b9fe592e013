"""furrow: resolution-independent grooves for USD.

Importing furrow registers the furrow USD schema plugin (GrooveProfile,
GrooveSet, GrooveSurfaceAPI, GrooveRenderSettingsAPI) with USD's plugin
registry, so that stages opened afterwards see the types. It must happen
before anything touches UsdValidation's ValidationRegistry, which does not
see plugins registered later; furrow.validation relies on this import order.
"""
from .interrupts import held_during_import

with held_during_import():  # a Ctrl-C meanwhile is not lost inside pxr's import
    from ._plugin import PLUGIN_DIR, register_plugin

    register_plugin()

__all__ = ["PLUGIN_DIR", "register_plugin"]
__version__ = "0.1.0"
