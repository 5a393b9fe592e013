"""Example scenes: small stage builders (scenekit) and the stages in stages/."""
