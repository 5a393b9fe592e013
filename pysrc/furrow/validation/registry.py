"""Register furrow's rules with USD's UsdValidation framework.

Each rule becomes one prim validator named rule.id ("furrow:..."), with
keywords ["furrow"] and the rule's schemas as schemaTypes, so that
UsdValidation.ValidationContext runs it on the matching prims only and it
composes with USD's own validators.

A validator declared under "Validators" in the furrow plugin's plugInfo.json
(see plug_info_validators) takes its metadata from there and is registered
by name (RegisterPluginPrimValidator); otherwise the metadata is passed
explicitly (RegisterPrimValidator). The ValidationRegistry reads plugInfo
metadata only when it is first created, which is why the parent package
registers the schema plugin on import, before this module runs.
"""
import contextlib
import threading
from typing import Optional

from pxr import Usd, UsdValidation

from .finding import Finding
from .rules import RULES, Rule

KEYWORDS = ["furrow"]


def register_validators() -> list:
    """Register every rule once (repeated calls are harmless).

    Returns the furrow validators, in RULES order.
    """
    registry = UsdValidation.ValidationRegistry()
    for rule in RULES:
        if not registry.HasValidator(rule.id):
            _register(registry, rule)
    return registry.GetOrLoadValidatorsByName([rule.id for rule in RULES])


def _register(registry: UsdValidation.ValidationRegistry, rule: Rule) -> None:
    task = prim_task(rule)
    if registry.GetValidatorMetadata(rule.id) is not None:  # from plugInfo.json
        registry.RegisterPluginPrimValidator(rule.id, task)
    else:
        registry.RegisterPrimValidator(metadata(rule), task)


def metadata(rule: Rule) -> UsdValidation.ValidatorMetadata:
    """Explicit validator metadata of a rule."""
    return UsdValidation.ValidatorMetadata(
        name=rule.id, doc=rule.doc, keywords=KEYWORDS,
        schemaTypes=rule.type_names())


def plug_info_validators() -> dict:
    """The "Validators" value declaring every rule in the plugin's plugInfo.json.

    UsdValidation prefixes each key with the plugin name, so key
    "ProfilePointCount" of plugin "furrow" declares furrow:ProfilePointCount.
    """
    declared = {rule.name: {"doc": rule.doc, "schemaTypes": rule.type_names()}
                for rule in RULES}
    return {"keywords": KEYWORDS, **declared}


def prim_task(rule: Rule):
    """The UsdValidation prim task of a rule: (prim, timeRange) -> errors;
    inside validate_stage (a StageRun) it only records the prim."""
    def task(prim: Usd.Prim, time_range) -> list:
        run = _run
        if run is not None:  # its context matched the rule's schemas already
            run.pending.append((rule, prim))
            return []
        if not rule.applies_to(prim):  # e.g. Validator.Validate on another prim
            return []
        return [validation_error(rule, prim, finding) for finding in _check(rule, prim)]
    return task


class StageRun:
    """One validate_stage. The ValidationContext calls the prim tasks from
    its worker threads, where every call into Python contends for the GIL
    (twice the calling thread's time, measured on 10,000 Xforms): the tasks
    only record (rule, prim) in `pending` and errors() checks them on the
    calling thread. A rule that reads only the prim's own values
    (Rule.per_prototype) is checked once per prototype prim for all its
    instance proxies, which are looked up only when it finds something
    (`proxied`: (rule, dispatch.Proxied))."""

    def __init__(self):
        self.pending = []
        self.proxied = []

    def errors(self) -> list:
        """[(rule, UsdValidation.ValidationError)] of the recorded prims."""
        errors = [(rule, validation_error(rule, prim, finding))
                  for rule, prim in self.pending for finding in _check(rule, prim)]
        for rule, item in self.proxied:
            findings = _check(rule, item.prim)
            stage = item.prim.GetStage()
            for proxy in map(stage.GetPrimAtPath, item.proxy_paths()) if findings else ():
                errors += [(rule, validation_error(rule, proxy, f)) for f in findings]
        return errors


_run = None  # the StageRun of the validate_stage in progress
# The tasks run on the context's worker threads, so the run cannot be per
# calling thread: validate_stage calls from several threads take turns.
_run_lock = threading.Lock()


@contextlib.contextmanager
def stage_run():
    global _run
    with _run_lock:
        _run = StageRun()
        try:
            yield _run
        finally:
            _run = None


def _check(rule: Rule, prim: Usd.Prim) -> list:
    try:
        return rule.check(prim)
    except Exception as exc:  # e.g. an attribute authored with a foreign type
        return [Finding(None, "cannot be checked: " + _one_line(exc))]


def validation_error(rule: Rule, prim: Usd.Prim,
                     finding: Finding) -> UsdValidation.ValidationError:
    """The ValidationError of a finding; its site carries the authoring layer."""
    path = prim.GetPath()
    if finding.property:
        path = path.AppendProperty(finding.property)
    site = UsdValidation.ValidationErrorSite(
        prim.GetStage(), path, authoring_layer(prim, finding.property))
    return UsdValidation.ValidationError(
        rule.error, UsdValidation.ValidationErrorType.Error, [site],
        finding.message)


_VALUE_FIELDS = ("default", "timeSamples", "targetPaths")


def authoring_layer(prim: Usd.Prim, property: Optional[str]):
    """The strongest layer with a value opinion on the property (from its
    PropertyStack), else with an opinion on the prim; None if there is none."""
    specs = [] if not property else [
        spec for spec in prim.GetProperty(property).GetPropertyStack()
        if any(map(spec.HasInfo, _VALUE_FIELDS))]
    specs += prim.GetPrimStack()
    return specs[0].layer if specs else None


def _one_line(exc: Exception) -> str:
    lines = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {lines[-1].strip() if lines else ''}"
