"""Validate files and stages through UsdValidation and map errors to Issues."""
from pxr import Usd, UsdValidation

from ..errors import FurrowError
from ..stage_index import StageIndex
from ..stage_io import open_stage
from .composition import composition_warnings
from .registry import register_validators, stage_run
from .report import Issue
from .rules import Rule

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
    """Run every furrow validator on the stage through a ValidationContext.

    `label` names the root layer in issues (default: its identifier).
    Composition and material warnings (composition.py) come with them;
    `index` is the stage's StageIndex when the caller has one.
    """
    context = UsdValidation.ValidationContext(register_validators())
    root = label or stage.GetRootLayer().identifier
    with stage_run() as run:
        context.Validate(stage)  # no errors: the tasks record their prims in the run
    issues = [_issue(error, stage, root, rule) for rule, error in run.errors()]
    issues += composition_warnings(stage, root, index or StageIndex(stage))
    return sorted(issues, key=Issue.sort_key)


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
