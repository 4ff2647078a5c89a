"""The CanX-4&5 mission end to end through the command line, shortened to 2 orbits per
formation, and its report checked in a real browser (Debian's chromium, installed by
scripts/test.sh)."""

import json
import math
import re
import shutil
import subprocess
import sys
import tempfile

import formflight as ff
import numpy as np
import pytest
from formflight.scenario.loader import builtin_text

KINDS = ["separation", "formation", "reconfiguration", "formation", "reconfiguration", "formation",
         "reconfiguration", "formation"]


@pytest.fixture(scope="module")
def short_mission(tmp_path_factory):
    d = tmp_path_factory.mktemp("mission")
    text = builtin_text("canx45")
    short = re.sub(r"(?m)^orbits = 50$", "orbits = 2", text)
    assert short.count("orbits = 2") == 4
    (d / "canx45_short.toml").write_text(short)
    out = d / "out"
    proc = subprocess.run([sys.executable, "-m", "formflight", "run", str(d / "canx45_short.toml"), "--out", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    # The table beside the paper's Table 1 is printed.
    assert "Table 1" in proc.stdout and "ATO -> PCO" in proc.stdout and "6.93" in proc.stdout
    return proc, out, None


def test_regression_pin_mission_through_the_core_config(short_mission):
    # Regression pin of the 2-orbit canx45, seed 0. First pinned from the run before the
    # mission's simulation was built from the core config (the then FionaConfig/MissionSpec
    # path gave the same history, bit for bit: 0.4748124652144162); re-pinned when firings
    # began to wait for their slew and maneuvers to be planned from the thrust axis they start
    # with (docs/models/attitude_prediction.md) (0.4826548662284807); re-pinned when canx45's
    # outages began to follow the antenna's geometry, the deputy starting with its antenna at
    # the zenith, and the filter was told of the separation springs (docs/models/gps_outages.md).
    _, out, _ = short_mission
    assert json.loads((out / "summary.json").read_text())["total_dv_m_s"] == 0.482906737124558


def test_summary_structure_and_bounds(short_mission):
    r, out, _ = short_mission
    s = json.loads((out / "summary.json").read_text())
    assert s["scenario"] == "canx45" and s["seed"] == 0
    assert [p["kind"] for p in s["phases"]] == KINDS
    for p in s["phases"]:
        assert set(p) >= {"name", "kind", "orbits", "dv_m_s", "dv_per_orbit_m_s", "rms_tracking_error_m",
                          "max_tracking_error_m", "overshoot_m"}
        assert p["dv_m_s"] > 0
        if p["kind"] == "formation":
            assert p["rms_tracking_error_m"] < 1.0  # mission requirement
            assert p["overshoot_m"] is None
        else:
            assert p["rms_tracking_error_m"] is None
            # Planned with SQP, corrected once mid-course, flown with thrust errors and
            # the EKF: the arrival is within the paper's 2.5 m constraint.
            assert p["overshoot_m"] < 2.5
    dv_sum = sum(p["dv_m_s"] for p in s["phases"])
    assert s["total_dv_m_s"] == pytest.approx(dv_sum, rel=1e-9)
    assert s["total_dv_m_s"] < s["dv_budget_m_s"] == pytest.approx(14.22, abs=0.01)
    # Propellant and dV agree through the rocket equation.
    m0 = ff.load("canx45").deputy.wet_mass_kg
    dv_rocket = 35.0 * 9.80665 * math.log(m0 / (m0 - s["propellant_used_kg"]))
    assert s["total_dv_m_s"] == pytest.approx(dv_rocket, rel=1e-6)


def test_outputs_on_disk(short_mission):
    import pyarrow.parquet as pq

    r, out, files = short_mission
    t = pq.read_table(out / "history.parquet")
    for col in ("t_s", "rel_pos_hill_x_m", "chief_pos_eci_x_m", "dv_m_s", "tracking_error_m", "gps_available"):
        assert col in t.column_names
    assert np.all(np.diff(t.column("t_s").to_numpy()) > 0)
    for name in ("hill_path.png", "tracking_and_dv.png", "attitude_targets.png", "outage_timeline.png", "report.html"):
        assert (out / name).stat().st_size > 1000, name


def test_firings_start_on_target_and_the_filter_stays_consistent(short_mission):
    # No firing starts with the recorded thrust axis more than 5 deg from its direction (the
    # gate is 2 deg, the thruster's own error 0.5 deg per axis), and past the filter's
    # start-up the NEES never stays above its 99.9 % chi-square bound (12 states) for more
    # than one GPS update (one 5 s record).
    import pyarrow.parquet as pq
    from formflight.mission.firing_checks import firing_axis_errors_deg, nees_excursions

    _, out, _ = short_mission

    def read(name):
        t = pq.read_table(out / name)
        return {k: c.to_numpy() for k, c in zip(t.column_names, t.columns)}

    h, f = read("history.parquet"), read("firings.parquet")
    err = firing_axis_errors_deg(h, f)
    assert len(err) > 100 and err.max() < 5.0
    assert np.median(err) < 1.0
    late = [x for x in nees_excursions(h) if x[0] > 60.0]
    assert all(n <= 1 for _, _, n in late), late


def test_report_renders_in_headless_chromium(short_mission):
    _, out, _ = short_mission
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    assert browser, "chromium is required (scripts/test.sh installs Debian's chromium)"
    profile = tempfile.mkdtemp()
    proc = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0", "--virtual-time-budget=8000",
         "--dump-dom", (out / "report.html").as_uri()],
        capture_output=True, text=True, timeout=120)
    shutil.rmtree(profile, ignore_errors=True)
    dom = proc.stdout
    start = dom.index('<div id="render-check">') + len('<div id="render-check">')
    check = json.loads(dom[start:dom.index("</div>", start)])
    assert check["errors"] == []
    # The four mission figures and the review sections' three (navigation, tracking per axis, propellant).
    assert check["figures"] == 7 and check["broken_figures"] == 0
    assert check["hill3d"]["points_drawn"] > 0
    assert check["table_rows"] == 10
    assert "Uncaught" not in proc.stderr


def test_station_keeping_scenario_runs_through_the_cli(tmp_path):
    text = builtin_text("sk_pco100")
    (tmp_path / "sk.toml").write_text(re.sub(r"(?m)^orbits = 50$", "orbits = 3", text))
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "formflight", "run", str(tmp_path / "sk.toml"), "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["formation"] == "pco" and s["orbits"] == 3
    assert 0 < s["rms_tracking_error_m"] < 0.25
    assert (out / "manifest.json").exists() and (out / "ephemeris.parquet").exists()
