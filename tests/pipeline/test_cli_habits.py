"""--version, exit codes in --help, -q / -v, ALF_PROGRESS lines off a
terminal, load time beside render time."""
import subprocess
import sys

import furrow
from pipeline_stages import grooved_plane


def furrow_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "furrow.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


def test_version_and_exit_codes_in_help():
    r = furrow_cli("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"furrow {furrow.__version__}"
    for args in ([], ["render"], ["farm"]):
        r = furrow_cli(*args, "--help")
        assert r.returncode == 0 and "exit codes:" in r.stdout and "130" in r.stdout


def test_verbosity_and_progress_lines(tmp_path):
    grooved_plane(str(tmp_path / "s.usda")).Save()
    r = furrow_cli("render", "s.usda", "-o", "o.exr", "--res", 16, 16, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stderr.splitlines()
    alf = [line for line in lines if line.startswith("ALF_PROGRESS ")]
    assert alf and alf[-1] == "ALF_PROGRESS 100%"  # stderr is a pipe, not a terminal
    summary = [line for line in lines if line.startswith("furrow render: ")]
    assert len(summary) == 1 and "load " in summary[0] and "render " in summary[0]
    r = furrow_cli("render", "s.usda", "-o", "o.exr", "--res", 16, 16, "-q", cwd=tmp_path)
    assert r.returncode == 0 and r.stderr == ""
    r = furrow_cli("render", "s.usda", "-o", "o.exr", "--res", 16, 16, "-v", cwd=tmp_path)
    assert "channels R G B A" in r.stderr
