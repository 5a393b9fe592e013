"""UsdSkel skinned meshes posed at the render time: pxr's UsdSkel bakes the
skinning (joint animation, linear blend skinning, blend shapes) of every
SkelRoot into the points and transforms of its meshes, written to the
stage's session layer (in memory: the files are never touched), so that the
mesh adapters read posed points like any other."""
from pxr import Gf, Usd, UsdSkel

from ..stage_index import StageIndex


def pose_skinned_meshes(stage: Usd.Stage, time: Usd.TimeCode, index: StageIndex) -> int:
    """Bake the SkelRoots at `time` (found through the stage's index);
    returns how many were posed."""
    roots = [UsdSkel.Root(p) for p in index.scene_prims_of(UsdSkel.Root)]
    if not roots:
        return 0
    # The earliest time is a query, not a time to bake at: the stage's start.
    t = stage.GetStartTimeCode() if time.IsEarliestTime() else time.GetValue()
    with Usd.EditContext(stage, stage.GetSessionLayer()):
        for root in roots:
            UsdSkel.BakeSkinning(root, Gf.Interval(t, t))
    return len(roots)
