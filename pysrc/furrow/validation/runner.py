"""Validate files and stages through UsdValidation and map errors to Issues."""
from pxr import Usd, UsdValidation

from ..errors import FurrowError
from ..stage_index import StageIndex
from ..stage_io import open_stage
from .composition import composition_warnings
from .dispatch import Dispatch
from .registry import register_validators, stage_run
from .report import Issue
from .rules import RULES, Rule

UNREADABLE = "furrow:FileUnreadable"
UNREADABLE_FIX = "check the path, or repair the file so USD can open it"


def validate_file(path: str) -> list[Issue]:
    """The issues of one file, labelled with `path` as given.

    A file that cannot be opened or parsed gives one issue with rule
    UNREADABLE (and no prim).
    """
    try:
        stage = open_stage(path)
    except FurrowError as exc:
        reason = " ".join(exc.message.split())  # parser messages end in "\n"
        return [Issue(path, None, None, UNREADABLE, "error", reason, UNREADABLE_FIX)]
    return validate_stage(stage, path)


def validate_stage(stage: Usd.Stage, label: str = "", index: StageIndex = None) -> list[Issue]:
    """Run every furrow rule on the prims a ValidationContext traversing the
    stage would give it (dispatch.py).

    The context runs the validators of the rules that depend on a prim's
    place (path, targets, ancestors) on the prims they apply to, instance
    proxies included. The per-prototype rules run on the calling thread:
    on the stage's own prims (after the rule's screen, if it has one) and
    once per prototype prim for its proxies (registry.StageRun).
    `label` names the root layer in issues (default: its identifier).
    Composition and material warnings (composition.py) come with them;
    `index` is the stage's StageIndex when the caller has one.
    """
    index = index or StageIndex(stage)
    dispatch = Dispatch(stage, index, RULES)
    validators = {v.GetMetadata().name: v for v in register_validators()}
    context = UsdValidation.ValidationContext(
        [validators[rule.id] for rule in RULES if not rule.per_prototype])
    placed = [prim for prim, rules in dispatch.world if not all(r.per_prototype for r in rules)]
    placed += [stage.GetPrimAtPath(path) for item in dispatch.proxied
               if not all(r.per_prototype for r in item.rules) for path in item.proxy_paths()]
    root = label or stage.GetRootLayer().identifier
    with stage_run() as run:
        if placed:
            context.Validate(placed)  # no errors: the tasks record their prims in the run
        for rule in RULES:
            if rule.per_prototype:
                _record(run, rule, dispatch)
    issues = [_issue(error, stage, root, rule) for rule, error in run.errors()]
    issues += composition_warnings(stage, root, index)
    return sorted(issues, key=Issue.sort_key)


def _record(run, rule: Rule, dispatch: Dispatch) -> None:
    """A per-prototype rule's prims: the stage's own, the screened ones left
    out, and one prim per prototype prim for its proxies."""
    prims = [prim for prim, rules in dispatch.world if rule in rules]
    if rule.screen and prims:
        prims = [prim for prim, sure in zip(prims, rule.screen(prims)) if not sure]
    run.pending += [(rule, prim) for prim in prims]
    run.proxied += [(rule, item) for item in dispatch.proxied if rule in item.rules]


def _issue(error: UsdValidation.ValidationError, stage: Usd.Stage, root: str,
           rule: Rule) -> Issue:
    site = error.GetSites()[0]
    where = site.GetProperty() if site.IsProperty() else site.GetPrim()
    layer = site.GetLayer()
    authored_elsewhere = layer and layer != stage.GetRootLayer()
    file = (layer.realPath or layer.identifier) if authored_elsewhere else root
    return Issue(
        file=file,
        prim=str(where.GetPrimPath()),
        property=where.GetName() if site.IsProperty() else None,
        rule=rule.id,
        severity=error.GetType().displayName.lower(),
        message=error.GetMessage(),
        fix=rule.fix)
