"""The tests build stages with the same helpers as the example stages."""
from furrow.examples.scenekit import *  # noqa: F401,F403
