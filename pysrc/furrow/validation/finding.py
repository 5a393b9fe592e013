"""What a rule reports: one defect on one property of the prim it checked."""
from dataclasses import dataclass
from typing import Optional


@dataclass(frozen=True)
class Finding:
    """A defect found by a rule.

    property: name of the offending property of the checked prim, or None
        when the defect is the prim itself (e.g. an API on the wrong type).
    message: one line saying what is wrong, naming the offending entries.
    """

    property: Optional[str]
    message: str
