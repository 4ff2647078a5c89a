"""Every FIONA example runs as a user runs it, and asserts what it shows."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(p.name for p in EXAMPLES.glob("fiona_*.py"))


@pytest.mark.parametrize("script", SCRIPTS)
def test_example_runs_and_asserts(script, tmp_path):
    proc = subprocess.run([sys.executable, str(EXAMPLES / script), str(tmp_path)], cwd=EXAMPLES,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert list(tmp_path.glob("*.png")), "the example writes its figure"
