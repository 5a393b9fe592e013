"""What the renderer does not honour, named once: `--stats` lists it under
`ignored` and the render prints one warning line for all of it.

Entries are short phrases ("prim type BasisCurves", "RectLight
inputs:texture:file", "shader ND_standard_surface_surfaceshader") with
the number of prims they affect and the first prim path as an example.
"""
from dataclasses import dataclass, field


@dataclass
class Ignored:
    entries: dict = field(default_factory=dict)  # what -> [count, first prim]
    warnings: list = field(default_factory=list)  # other one-line notes (defaults taken)

    def add(self, what: str, prim) -> None:
        entry = self.entries.setdefault(what, [0, str(prim.GetPath()) if prim else ""])
        entry[0] += 1

    def warn(self, text: str) -> None:
        if text not in self.warnings:
            self.warnings.append(text)

    def as_stats(self) -> list:
        return [{"what": w, "prims": n, "example": p} for w, (n, p) in sorted(self.entries.items())]

    def summary(self) -> str:
        """One line naming every ignored feature, or '' when nothing is."""
        if not self.entries:
            return ""
        items = ", ".join(f"{w} ({n}x, e.g. {p})" if p else w
                          for w, (n, p) in sorted(self.entries.items()))
        return f"ignored (not rendered): {items}"
