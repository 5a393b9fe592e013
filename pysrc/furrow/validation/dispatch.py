"""Which rules check which prims, found without visiting every instance proxy.

A ValidationContext handed the stage walks it through instance proxies
(the default predicate) and calls, from its worker threads, every
validator whose schemas match: with 10,000 instances of a prototype that
is 10,000 Python calls per rule and prototype prim, each contending for
the GIL. The dispatch finds the same (rule, prim) pairs from the
StageIndex (the rules of a prim depend only on its type name and applied
API schemas, looked up once per pair) and from one walk of each
prototype that has instances outside prototypes: a prim of the prototype
stands for its instance proxies under every such instance (proxies of
instances nested in it included, the walk going through them).
"""
from dataclasses import dataclass

from pxr import Sdf, Usd

from ..stage_index import StageIndex

_PROXIES = Usd.TraverseInstanceProxies(Usd.PrimDefaultPredicate)


@dataclass
class Proxied:
    """A prim of a prototype and the rules that apply to it; its instance
    proxies are at each instance's path + rel."""
    prim: Usd.Prim
    rel: Sdf.Path
    instances: list  # Sdf.Path of the prototype's instances outside prototypes
    rules: tuple

    def proxy_paths(self) -> list:
        return [path.AppendPath(self.rel) for path in self.instances]


class Dispatch:
    """world: [(prim, rules)] of the stage's own prims that some rule
    applies to; proxied: [Proxied] for the instance proxies."""

    def __init__(self, stage: Usd.Stage, index: StageIndex, rules):
        self._rules, self._of = rules, {}  # (type name, applied) -> rules
        self.world = [(prim, found) for prim, pair in zip(index.prims, index.schemas)
                      for found in (self._rules_of(prim, pair),) if found]
        self.proxied = []
        for prototype in stage.GetPrototypes():
            # The instances the stage's traversal reaches (not those in classes);
            # those nested in other prototypes are walked through their proxies.
            instances = [i.GetPath() for i in prototype.GetInstances()
                         if not i.IsInPrototype() and Usd.PrimDefaultPredicate(i)]
            if not instances:
                continue
            root = prototype.GetPath()
            it = iter(Usd.PrimRange(prototype, _PROXIES))
            next(it)  # the root stands for the instance prims, which are the stage's own
            for prim in it:
                pair = (prim.GetTypeName(), tuple(prim.GetAppliedSchemas()))
                found = self._rules_of(prim, pair)
                if found:
                    self.proxied.append(Proxied(prim, prim.GetPath().MakeRelativePath(root),
                                                instances, found))

    def _rules_of(self, prim, pair) -> tuple:
        found = self._of.get(pair)
        if found is None:
            found = self._of[pair] = tuple(r for r in self._rules if r.applies_to(prim))
        return found
