"""The maneuver table example runs and asserts what it shows (fewer seeded runs here)."""

import importlib.util
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "reconfiguration_table.py"


def test_reconfiguration_table_example(capsys):
    spec = importlib.util.spec_from_file_location("reconfiguration_table", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    rows = mod.main(["--seeds", "16"])
    out = capsys.readouterr().out
    assert "extra dV of the optimized method" in out
    assert len(rows) == 8
    assert {r["maneuver"] for r in rows} == {"Separation", "ATO -> ATO", "ATO -> PCO", "PCO -> PCO"}
