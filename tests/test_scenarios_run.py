"""Every built-in scenario runs and shows what it claims (the mission, shortened, is
flown through the command line in test_mission.py, canx45_paper whole in test_canx45_paper.py)."""

import math
from pathlib import Path

import pytest
from formflight import scenarios_builtin
from formflight.runners import run_scenario
from formflight.scenario import load_scenario

SCENARIOS = sorted(Path(scenarios_builtin.__file__).parent.glob("*.toml"))


@pytest.mark.parametrize("path", [p for p in SCENARIOS if p.stem not in ("canx45", "canx45_paper")], ids=lambda p: p.stem)
def test_scenario_runs(path, tmp_path):
    sc = load_scenario(str(path))
    if sc.kind == "station_keeping":
        sc = sc.model_copy(update={"orbits": 3})
    if sc.kind == "cluster":
        sc = sc.model_copy(update={"animation_frames": 0, "figures": False})
    s = run_scenario(sc, tmp_path, seed=1)
    assert (tmp_path / "summary.json").exists() and (tmp_path / "manifest.json").exists()
    if sc.kind == "station_keeping":
        # Eyer et al. 2010: sub-metre tracking; this loop holds these formations within 25 cm.
        assert 0 < s["rms_tracking_error_m"] < 0.25
        assert 0 < s["dv_per_orbit_m_s"] < 0.1
    elif sc.kind == "propagation":
        # Free flight under J2..J6: every deputy stays within a few km of the chief.
        for d in s["deputies"].values():
            assert math.isfinite(d["max_range_m"]) and d["max_range_m"] < 10e3
    elif sc.kind == "cluster":
        # Kimmich 2009: the satellites never come closer than the keep-out radius.
        assert s["error"] is None and not s["keep_out_violated"]
        assert s["min_distance_m"] > sc.keep_out_m
        if sc.failure is None:
            # Table 1: an equilateral triangle of the designed spacing.
            d = list(s["final_pairwise_distance_m"].values())
            assert max(d) / min(d) - 1 < 0.05
            assert all(abs(x / sc.spacing_m - 1) < 0.10 for x in d)
