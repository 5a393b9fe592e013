"""Issues (findings mapped to files) and their text and JSON formatting."""
import dataclasses
import json
from typing import Iterable, Optional


@dataclasses.dataclass(frozen=True)
class Issue:
    """One reported problem.

    file: the layer that authored the offending opinion (else the root
        layer) as given on the command line or as the layer's path.
    prim, property: where; None when not applicable (property None: the
        prim itself; prim None: the whole file, e.g. it cannot be opened).
    rule: the rule id, e.g. "furrow:ProfilePointCount".
    """

    file: str
    prim: Optional[str]
    property: Optional[str]
    rule: str
    severity: str
    message: str
    fix: str

    def location(self) -> str:
        """FILE, FILE:PRIM or FILE:PRIM.PROPERTY."""
        where = self.file
        if self.prim:
            where += ":" + self.prim
            if self.property:
                where += "." + self.property
        return where

    def sort_key(self) -> tuple:
        """Orders issues by file, prim, property, then rule."""
        return (self.file, self.prim or "", self.property or "", self.rule,
                self.message)


def format_text(issues: list[Issue], files: int) -> str:
    """One line per issue and a summary line."""
    lines = [f"{i.location()}: {i.severity} [{i.rule}] {i.message} (fix: {i.fix})"
             for i in issues]
    lines.append(summary(issues, files))
    return "\n".join(lines)


def summary(issues: Iterable[Issue], files: int) -> str:
    """E.g. "2 errors in 3 files", "no errors in 1 file (2 warnings)"."""
    issues = list(issues)
    errors = sum(issue.severity == "error" for issue in issues)
    warnings = sum(issue.severity == "warning" for issue in issues)
    text = (f"{errors or 'no'} error{'' if errors == 1 else 's'} in "
            f"{files} file{'' if files == 1 else 's'}")
    return text + (f" ({warnings} warning{'' if warnings == 1 else 's'})" if warnings else "")


def format_json(issues: list[Issue]) -> str:
    """A JSON list of objects with the Issue fields as keys."""
    return json.dumps([dataclasses.asdict(issue) for issue in issues], indent=2)
