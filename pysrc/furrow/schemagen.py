"""Regenerate plugin/ from schemas/schema.usda with usd-core's usdGenSchema.

The schema is codeless (skipCodeGeneration), so usdGenSchema writes only
plugInfo.json and generatedSchema.usda. It leaves the plugin's Root,
ResourcePath and LibraryPath as placeholders for a build system to fill in;
a codeless plugin has no library, so they become "." / "." / "" and the
folder works wherever it is copied (the repo's plugin/ and the installed
package's furrow/plugin alike).

Usage: python -m furrow.schemagen SCHEMA_USDA OUT_DIR
"""
import json
import pathlib
import subprocess
import sys
import tempfile

PLACEHOLDERS = {
    "@PLUG_INFO_ROOT@": ".",
    "@PLUG_INFO_RESOURCE_PATH@": ".",
    "@PLUG_INFO_LIBRARY_PATH@": "",
}


def generate(schema: pathlib.Path, out_dir: pathlib.Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(
            [sys.executable, "-m", "pxr.Usd.usdGenSchema", "-q", str(schema), tmp],
            check=True,
            capture_output=True,  # usdGenSchema warns about C++ files a codeless schema lacks
            text=True,
        )
        info = (pathlib.Path(tmp) / "plugInfo.json").read_text()
        for key, value in PLACEHOLDERS.items():
            info = info.replace(key, value)
        # Parse once so a broken template fails here, not at plugin load.
        json.loads("\n".join(l for l in info.splitlines() if not l.startswith("#")))
        (out_dir / "plugInfo.json").write_text(info)
        (out_dir / "generatedSchema.usda").write_text(
            (pathlib.Path(tmp) / "generatedSchema.usda").read_text()
        )


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    generate(pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]))
