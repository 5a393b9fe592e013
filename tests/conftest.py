import pathlib
import sys

# Test helpers (stagekit, kernel references) import as top-level modules.
sys.path.insert(0, str(pathlib.Path(__file__).parent))

import furrow  # noqa: E402,F401  registers the schema plugin before any stage is opened
