"""report.html as a review artefact: a short mission and a station-keeping run with the
GPS/EKF, their reports opened in headless Chromium (every review section present and
non-empty, the 3D path drawn, no script error, the file small enough to mail), screenshots
written for a person to look at, and the report's numbers checked against independent
truths (the rocket equation, the core's Hill rotation, chi-square tables, the core's RMS)."""

import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import formflight
import numpy as np
import pytest
from formflight.frames import hill_from_eci
from formflight.report import review_data as rd
from formflight.report.review_figures import envelope
from formflight.report.review_sections import RunView
from formflight.runners import run_scenario

SECTIONS = ("provenance", "navigation", "burns", "tracking-axes", "propellant", "hill-path")
MAX_REPORT_BYTES = 2_000_000
# Screenshots stay here for a reviewer when FORMFLIGHT_SCREENSHOTS names a folder.
SHOTS = os.environ.get("FORMFLIGHT_SCREENSHOTS")


def _station_keeping(errors: bool = True):
    sc = formflight.load("sk_ato1000")
    upd = {"orbits": 3, "navigation": sc.navigation.model_copy(update={"mode": "hybrid"})}
    if not errors:
        upd["thruster"] = sc.thruster.model_copy(update={"magnitude_error_sigma_frac": 0.0,
                                                         "direction_error_sigma_deg": 0.0})
    return sc.model_copy(update=upd)


def _short_mission(name: str = "canx45"):
    sc = formflight.load(name)
    phases = [p.model_copy(update={"orbits": 2}) if type(p).__name__ == "FormationPhase" else p for p in sc.phases]
    return sc.model_copy(update={"phases": phases})


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = {}
    for name, sc in (("station_keeping", _station_keeping()), ("mission", _short_mission()),
                     ("mission_paper", _short_mission("canx45_paper"))):
        d = tmp_path_factory.mktemp(name)
        run_scenario(sc, d, seed=3)
        out[name] = (sc, d)
    return out


def _chromium(args: list[str]) -> subprocess.CompletedProcess:
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    assert browser, "chromium is required (scripts/test.sh installs Debian's chromium)"
    profile = tempfile.mkdtemp()
    try:
        return subprocess.run(
            [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={profile}", "--virtual-time-budget=8000", *args],
            capture_output=True, text=True, timeout=180)
    finally:
        shutil.rmtree(profile, ignore_errors=True)


@pytest.mark.parametrize("kind", ["station_keeping", "mission"])
def test_review_sections_render_in_headless_chromium(runs, kind):
    _, d = runs[kind]
    report = d / "report.html"
    assert report.stat().st_size <= MAX_REPORT_BYTES
    text = report.read_text()
    # Offline: nothing is fetched from elsewhere.
    assert "http://" not in text and "https://" not in text
    dom = _chromium(["--dump-dom", report.as_uri()]).stdout
    start = dom.index('<div id="render-check">') + len('<div id="render-check">')
    check = json.loads(dom[start:dom.index("</div>", start)])
    assert check["errors"] == []
    assert check["broken_figures"] == 0
    for sid in SECTIONS:
        assert sid in check["sections"], sid
        sec = check["sections"][sid]
        assert sec["broken_figures"] == 0
    for sid in ("provenance", "navigation", "burns", "tracking-axes", "propellant"):
        assert check["sections"][sid]["table_rows"] > 0, sid
    for sid in ("navigation", "tracking-axes", "propellant"):
        assert check["sections"][sid]["figures"] == 1, sid
    assert check["hill3d"]["points_drawn"] > 100
    assert check["hill3d"]["phases_shown"] == (8 if kind == "mission" else 1)
    shot_dir = Path(SHOTS) if SHOTS else d
    shot_dir.mkdir(parents=True, exist_ok=True)
    shot = shot_dir / f"report_{kind}.png"
    _chromium(["--hide-scrollbars", "--window-size=1200,9000", f"--screenshot={shot}", report.as_uri()])
    assert shot.stat().st_size > 50_000  # a page of tables and figures, not a blank one


def test_provenance_names_the_changed_settings(runs):
    sc, d = runs["station_keeping"]
    text = (d / "report.html").read_text()
    diff = rd.non_default_settings(sc)
    # The two settings the test changed from the built-in scenario, and nothing it did not.
    assert diff["orbits"] == 3 and diff["navigation.mode"] == "hybrid"
    assert "thruster.thrust_n" not in diff
    for key in diff:
        assert f"<code>{key}</code>" in text
    assert "navigation.gps.rel_pos_sigma_m" in text and "thruster.direction_error_sigma_deg" in text
    assert "The truth world is the onboard model" in text


def test_nees_bounds_match_the_chi_square_table():
    # 2.5 % and 97.5 % points of chi-square with 12 degrees of freedom (standard tables).
    lo, hi = rd.nees_bounds(12, 0.95)
    assert lo == pytest.approx(4.404, abs=5e-4) and hi == pytest.approx(23.337, abs=5e-4)


def test_burn_dv_sums_to_the_rocket_equation():
    """With no thrust-magnitude error the burn table's dV (thrust x on-time / mass) adds up
    to the rocket equation of the propellant the run used."""
    sc = _station_keeping(errors=False)
    r = formflight.run(sc, seed=3)
    b = rd.burn_log(r.history, r.firings, sc.thruster.thrust_n)
    m0 = sc.deputy.wet_mass_kg
    rocket = sc.thruster.isp_s * 9.80665 * np.log(m0 / (m0 - r.summary["propellant_used_kg"]))
    # Within a firing the mass falls by ~1e-5 of itself: F t / m0 and the rocket equation
    # differ by half of that.
    assert b.dv_m_s.sum() == pytest.approx(rocket, rel=1e-5)
    assert b.dv_m_s.size == r.summary["firings"]


def test_planned_burns_point_within_the_drawn_direction_error(runs):
    """A planned burn fires along its Hill direction plus a drawn error of
    thruster.direction_error_sigma_deg (0.5 deg): a 2D Gaussian, so every angle of the few
    maneuver burns stays below 6 sigma (probability of one exceeding it ~1e-8 each)."""
    sc, d = runs["mission"]
    import pyarrow.parquet as pq

    h = pq.read_table(d / "history.parquet").to_pydict()
    f = pq.read_table(d / "firings.parquet").to_pydict()
    h = {k: np.asarray(v) for k, v in h.items()}
    f = {k: np.asarray(v) for k, v in f.items()}
    summary = json.loads((d / "summary.json").read_text())
    v = RunView(summary, h, f, sc)
    b = rd.burn_log(h, f, v.thrust_n)
    man = np.isin(b.phase_row, [k for k, p in enumerate(v.phases) if p["kind"] != "formation"])
    assert man.sum() >= 8
    assert np.all(b.angle_deg[man] < 6 * sc.thruster.direction_error_sigma_deg)
    assert np.allclose(np.linalg.norm(b.dir_hill, axis=1), 1.0)


def test_hill_axes_match_the_core_rotation():
    rng = np.random.default_rng(5)
    pos = rng.normal(0, 7e6, (20, 3))
    vel = np.cross([0, 0, 1.0], pos) * 1e-3 + rng.normal(0, 50, (20, 3))
    mine = rd.hill_axes(pos, vel)
    for k in range(20):
        core = hill_from_eci(np.concatenate([pos[k], vel[k]]))
        assert np.allclose(mine[k], core, atol=1e-12)


def test_axis_rms_adds_up_to_the_summary_rms():
    """Per-axis RMS after entry, summed in squares, is the summary's RMS tracking error
    (the core's, from the norm of the same error)."""
    sc = _station_keeping()
    r = formflight.run(sc, seed=3)
    v = RunView(r.summary, r.history, r.firings, sc)
    (a,) = rd.tracking_rms_by_axis(r.history, v.formations(), v.period_s)
    total = np.sqrt(sum(x ** 2 for x in a.rms_after_entry_m.values()))
    assert total == pytest.approx(r.summary["rms_tracking_error_m"], rel=1e-9)
    m = r.history["tracking_error_m"] > 0
    assert np.allclose(np.linalg.norm(rd.tracking_by_axis(r.history), axis=1)[m], r.history["tracking_error_m"][m],
                       atol=1e-5)


def test_envelope_keeps_every_extreme():
    t = np.linspace(0, 1, 100_001)
    y = np.sin(40 * t) + (t == t[77_777]) * 5.0
    te, ye = envelope(t, y, 500)
    assert ye.size <= 1000
    assert ye.max() == y.max() and ye.min() == y.min()
    assert np.all(np.diff(te) >= 0)


def test_figures_11_and_12_are_the_papers_formations():
    """Fig. 11 is the 1000 m ATO and Fig. 12 the 100 m PCO (not the first PCO flown, 50 m)."""
    from formflight.plotting.attitude_target_figures import pick_formations

    spec = formflight.load("canx45")
    forms = [(k, ph.formation.kind, float(ph.formation.separation_m)) for k, ph in enumerate(spec.phases)
             if hasattr(ph, "formation")]
    names = {k: ph.name for k, ph in enumerate(spec.phases)}
    assert [(names[row], fig) for row, fig in pick_formations(forms)] == [("1000 m ATO", 11), ("100 m PCO", 12)]


def test_hill_path_panels_share_one_scale():
    import matplotlib.pyplot as plt
    from formflight.plotting.hill_path_figures import equal_scale

    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    pts = np.array([[0.0, 0.0, 0.0], [0.1, 1000.0, -0.05]])
    equal_scale(ax, pts)
    spans = [np.diff(lim)[0] for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    plt.close(fig)
    assert spans == pytest.approx([1000.0, 1000.0, 1000.0])


@pytest.mark.parametrize("kind", ["mission", "mission_paper"])
def test_mission_report_states_conditions_ratios_and_requirements(runs, kind):
    """Both missions' reports, opened in Chromium: the conditions and requirements sections
    are present and filled, and say what the run used (canx45: formflight's corrections on,
    statistics after the first orbit; canx45_paper: the paper's, off and over all orbits)."""
    sc, d = runs[kind]
    report = d / "report.html"
    dom = _chromium(["--dump-dom", report.as_uri()]).stdout
    start = dom.index('<div id="render-check">') + len('<div id="render-check">')
    check = json.loads(dom[start:dom.index("</div>", start)])
    assert check["errors"] == []
    # Chief orbit, reference rule, mid-course, aim point, statistics, hand-off, truth, outages.
    assert check["sections"]["conditions"]["table_rows"] == 8
    # < 1 m control, < 10 cm relative navigation, 14.22 m/s of dV.
    assert check["sections"]["requirements"]["table_rows"] == 3
    text = report.read_text()
    for head in ("dV ratio", "error ratio", "error measures", "arrival position error"):
        assert head in text, head
    summary = json.loads((d / "summary.json").read_text())
    on = "off" if kind == "mission_paper" else "on"
    assert f"<td>aim-point correction</td><td>{on}</td>" in text
    assert f"<td>mid-course correction</td><td>{on}</td>" in text
    outages = "random (20-50 per orbit" if kind == "mission_paper" else "geometry (deputy antenna &gt; 70 deg"
    assert f"<td>GPS outages</td><td>{outages}" in text
    window = "RMS tracking error over all orbits" if kind == "mission_paper" else "RMS tracking error after entry"
    assert window in text
    assert f"e = {sc.chief.e:.4g}" in text
    # Both fly the onboard model as truth: the navigation verdict says so.
    assert sc.truth is None and "the 10 cm verdict is for a filter that knows the forces exactly" in text
    for q in summary["requirements"]:
        assert q["passed"] is not None and q["passed"] == (q["measured"] < float(q["limit"].split()[1]))
