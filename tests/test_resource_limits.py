"""Inputs that ask for more memory or steps than a run can have get a typed error naming the
setting, never an allocation abort: through the Python API and the CLI, under a 4 GiB
address-space limit (as `ulimit -v 4194304` sets it)."""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import textwrap
from pathlib import Path

import formflight as ff
import numpy as np
import pytest
from formflight.scenario import ScenarioError, validate_scenario
from formflight.scenario.preconditions import MAX_BUFFER_BYTES, MAX_STEPS

CAP_BYTES = 4 * 2**30
LEO = np.array([7.0e6, 0.0, 0.0, 0.0, 7546.05, 0.0])


def _cap():
    resource.setrlimit(resource.RLIMIT_AS, (CAP_BYTES, CAP_BYTES))


def _run_capped(args: list[str], **kw) -> subprocess.CompletedProcess:
    return subprocess.run(args, capture_output=True, text=True, timeout=240, preexec_fn=_cap, **kw)


def test_core_refuses_one_row_past_the_python_limit():
    # rows = ceil(duration / step) + 1 of 56 B (t + state): one row more than MAX_BUFFER_BYTES
    # holds is refused by the core, naming the argument, before anything is allocated.
    step = 10.0
    fit_rows = MAX_BUFFER_BYTES // 56
    with pytest.raises(ValueError, match=r"^duration = .*: a run whose records fit in 1\.07 GB") as exc:
        ff.propagate(LEO, fit_rows * step, step=step)
    assert f"this needs {fit_rows + 1} rows of 56 B" in str(exc.value)
    # The step limit: one step above MAX_STEPS is refused the same way.
    with pytest.raises(ValueError, match=r"^duration = .*: at most 1e9 integration steps"):
        ff.propagate(LEO, (MAX_STEPS + 1) * 1e-3, step=1e-3)


API_CASES = textwrap.dedent("""
    import json, sys
    import numpy as np
    import formflight as ff
    from formflight.fiona.station_keeping import run_station_keeping
    from formflight.fiona.settings import FionaConfig
    out = {}
    def case(name, fn):
        try:
            fn()
            out[name] = "completed"
        except Exception as exc:  # the type and the first line are what the test checks
            out[name] = type(exc).__name__ + ": " + str(exc).splitlines()[0]
    x0 = np.array([7.0e6, 0.0, 0.0, 0.0, 7546.05, 0.0])
    case("propagate_1e13", lambda: ff.propagate(x0, 1e13))
    case("propagate_dop853_1e13", lambda: ff.propagate(x0, 1e13, integrator="dop853"))
    case("propagate_batch_1e13", lambda: ff.propagate_batch(np.array([x0, x0]), 1e13))
    case("sk_orbits_100000", lambda: run_station_keeping(orbits=100000))
    case("sk_step_1e-6", lambda: run_station_keeping(FionaConfig(step_s=1e-6), orbits=3))
    case("propagate_small", lambda: ff.propagate(x0, 6000.0))
    print(json.dumps(out))
""")


def test_api_cases_under_a_4_gib_address_space():
    res = _run_capped([sys.executable, "-c", API_CASES])
    assert res.returncode == 0, res.stderr[-2000:]
    got = json.loads(res.stdout.strip().splitlines()[-1])
    for name in ("propagate_1e13", "propagate_dop853_1e13", "propagate_batch_1e13"):
        assert got[name].startswith(("ValueError: ", "InputError: ")), got[name]
        assert "duration" in got[name], got[name]
    assert got["sk_orbits_100000"].startswith(("ValueError: duration_s = ", "InputError: duration_s = ")), got
    assert "117273867 rows of 600 B" in got["sk_orbits_100000"]  # 100000 orbits of 5863.7 s at 5 s, 75 x 8 B
    assert got["sk_step_1e-6"].startswith(("ValueError: duration_s = ", "InputError: duration_s = ")), got
    assert "integration steps" in got["sk_step_1e-6"]
    assert got["propagate_small"] == "completed"


NEWER_API_CASES = textwrap.dedent("""
    import json
    import numpy as np
    import formflight as ff
    from formflight import gnss
    out = {}
    def case(name, fn):
        try:
            r = fn()
            arrays = [v for v in vars(r).values() if isinstance(v, np.ndarray)] if hasattr(r, "__dict__") else [r]
            bad = any(isinstance(a, np.ndarray) and a.dtype.kind == "f" and not np.isfinite(a).all() for a in arrays)
            out[name] = "completed with a non-finite value" if bad else "completed"
        except Exception as exc:
            out[name] = type(exc).__name__ + ": " + " ".join(str(exc).split())
    L1 = "1 25544U 98067A   19343.69339541  .00001764  00000-0  38792-4 0  9991"
    L2 = "2 25544  51.6439 211.2001 0007417  17.6667  85.6398 15.50103472202482"
    sk = {"kind": "station_keeping", "orbits": 2, "navigation": {"mode": "perfect"}}
    tle = {"kind": "propagation", "orbits": 1, "epoch": "2019-12-09T18:00:00",
           "chief": {"tle": {"line1": L1, "line2": L2}}}
    case("truth_70x70", lambda: ff.run({**sk, "truth": {"gravity_degree": 70, "gravity_order": 70}}))
    case("truth_feather_chief", lambda: ff.run({**sk, "truth": {"chief_mass_kg": 1e-9, "drag": "exponential",
                                                                 "area_model": "cannonball", "area_m2": 100.0}}))
    case("truth_orbits_1e5", lambda: ff.run({**sk, "orbits": 100000, "truth": {}}))
    case("tle_60_years_later", lambda: ff.run({**tle, "epoch": "2079-12-09T18:00:00"}))
    case("tle_with_drag", lambda: ff.run({**tle, "dynamics": {"drag": True, "ballistic_coeff_kg_m2": 0.5}}))
    case("ndm_not_an_ndm", lambda: ff.run({**tle, "chief": {"ndm": {"file": "/bin/ls"}}}))
    case("run_none", lambda: ff.run(None))
    case("run_missing_file", lambda: ff.run("/nonexistent/x.toml"))
    t = np.arange(0.0, 600.0, 10.0)
    c = np.tile([7.0e6, 0, 0, 0, 7546.05, 0], (len(t), 1))
    d = c + [0, 100.0, 0, 0, 0, 0]
    case("gnss_ok", lambda: gnss.relative_navigation(t, c, d))
    case("gnss_nan_state", lambda: gnss.relative_navigation(t, np.where(np.arange(len(t))[:, None] == 3, np.nan, c), d))
    case("gnss_time_backwards", lambda: gnss.relative_navigation(t[::-1].copy(), c, d))
    case("gnss_mask_1e9", lambda: gnss.relative_navigation(t, c, d, receiver={"mask_angle_deg": 1e9}))
    n = 10**7
    case("gnss_1e7_epochs", lambda: gnss.relative_navigation(np.arange(0.0, n), np.broadcast_to(c[0], (n, 6)),
                                                             np.broadcast_to(d[0], (n, 6))))
    case("gnss_constellation_nan", lambda: gnss.nominal_constellation_gcrf(float("nan")))
    print(json.dumps(out))
""")


def test_newer_entry_points_under_a_4_gib_address_space():
    # The [truth] world, TLE/OEM chief sources, formflight.run and formflight.gnss with bad
    # and extreme inputs, in one process capped at 4 GiB: each a typed error or completion.
    res = _run_capped([sys.executable, "-c", NEWER_API_CASES])
    assert res.returncode == 0, res.stderr[-2000:]
    got = json.loads(res.stdout.strip().splitlines()[-1])
    for name in ("truth_70x70", "tle_with_drag", "gnss_ok"):
        assert got[name] == "completed", (name, got[name])
    # B = 1e-9 kg / (2.2 x 100 m^2): the first step diverges and the bound-orbit rule stops it.
    assert got["truth_feather_chief"].startswith("SimulationStopped: chief left every bound Earth orbit at t = ")
    assert got["truth_orbits_1e5"].startswith("ScenarioError: orbits: value 100000")
    assert got["tle_60_years_later"].startswith("ScenarioError: epoch: ")
    assert got["ndm_not_an_ndm"].startswith("ScenarioError: chief.ndm: ")
    assert got["run_none"].startswith("InputError: scenario = NoneType: ")
    assert got["run_missing_file"].startswith("ScenarioError: <file>: ")
    assert got["gnss_nan_state"] == "InputError: chief[3] = a non-finite state: finite states [m, m/s]"
    assert got["gnss_time_backwards"].startswith("InputError: t_s = ")
    assert got["gnss_mask_1e9"].startswith("InputError: gnss.mask_angle_deg = ")
    # 1e7 epochs of 424 B (estimate, truth, counts) = 4.24 GB > 1 GiB: refused, once an abort.
    assert got["gnss_1e7_epochs"].startswith("InputError: t_s = 10000000 epochs: a run whose records fit in 1.07 GB")
    assert got["gnss_constellation_nan"].startswith("InputError: t_s = nan: ")


def _file(tmp: Path, name: str, text: str) -> Path:
    p = tmp / f"{name}.toml"
    p.write_text('schema_version = 1\n' + textwrap.dedent(text), encoding="utf-8")
    return p


CLI_CASES = {
    "sk_step_1e-6": ("dynamics.step_s", 'kind = "station_keeping"\norbits = 3\n[dynamics]\nstep_s = 1e-6\n'),
    "sk_orbits_100000": ("orbits", 'kind = "station_keeping"\norbits = 100000\n'),
    "mission_long": ("phases", 'kind = "mission"\n' + "".join(
        '[[phases]]\nkind = "formation"\norbits = 1000\n' for _ in range(3))),
    "propagation_fine_output": ("output_step_s", 'kind = "propagation"\norbits = 10000\noutput_step_s = 1.0\n'
                                                 '[dynamics]\nstep_s = 1.0\n'),
    "cluster_tiny_step": ("dynamics.step_s", 'kind = "cluster"\nduration_s = 864000.0\nreplan_s = 1.0\nt_f_s = 200.0\n'
                                            '[dynamics]\nstep_s = 1e-3\n[[satellites]]\nname = "lead"\nrole = "lead"\n'
                                            'pos_x_m = 7000000.0\npos_y_m = 0.0\n[[satellites]]\nname = "c1"\n'
                                            'pos_x_m = 7001000.0\npos_y_m = 0.0\n'),
}


@pytest.mark.parametrize("name", sorted(CLI_CASES))
def test_cli_run_refuses_before_starting_under_the_cap(tmp_path, name):
    key, text = CLI_CASES[name]
    path = _file(tmp_path, name, text)
    with pytest.raises(ScenarioError) as exc:  # the same refusal through the Python API
        from formflight.scenario import load_scenario

        load_scenario(path)
    assert any(p.path == key for p in exc.value.problems), [p.line() for p in exc.value.problems]
    out = tmp_path / "out"
    exe = Path(sys.executable).with_name("formflight")
    res = _run_capped([str(exe), "run", str(path), "--out", str(out)])
    assert res.returncode == 2, (res.returncode, res.stderr[-2000:])
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"{key}: value "), lines
    assert not out.exists() or not any(out.iterdir())


def test_cli_propagate_far_too_long_is_refused_under_the_cap(tmp_path):
    exe = Path(sys.executable).with_name("formflight")
    res = _run_capped([str(exe), "propagate", "--orbits", "1e9", "--out", str(tmp_path / "t.csv")])
    assert res.returncode == 2, res.stderr
    assert res.stderr.startswith("error: --orbits = "), res.stderr
    assert not (tmp_path / "t.csv").exists()


def test_validate_accepts_what_fits():
    # 1000 orbits of station keeping at 650 km: 1000 x 1173 rows x 600 B = 0.66 GiB, within the limit.
    m = validate_scenario({"kind": "station_keeping", "orbits": 1000})
    assert m.orbits == 1000


CORPUS_UNDER_CAP = textwrap.dedent("""
    import json, sys, tempfile
    from pathlib import Path
    from typer.testing import CliRunner
    from formflight.cli.main import app
    codes = {}
    for path in sorted(Path(sys.argv[1]).glob("*.toml")):
        with tempfile.TemporaryDirectory() as out:
            res = CliRunner().invoke(app, ["run", str(path), "--out", out + "/r"])
            codes[path.stem] = res.exit_code
    # Inputs that pass the checker complete under the cap too (short runs of each kind).
    for name in ("propagation_demo", "kimmich2009"):
        with tempfile.TemporaryDirectory() as out:
            codes[name] = CliRunner().invoke(app, ["run", name, "--out", out + "/r"]).exit_code
    print(json.dumps(codes))
""")


def test_every_bad_file_and_good_runs_under_a_4_gib_address_space():
    # The whole bad-input corpus through `run` in one process capped at 4 GiB: each is exit 2
    # (no abort, which would end the process and the loop), and shipped scenarios complete.
    corpus = Path(__file__).parent / "data" / "bad_scenarios"
    res = _run_capped([sys.executable, "-c", CORPUS_UNDER_CAP, str(corpus)])
    assert res.returncode == 0, res.stderr[-2000:]
    codes = json.loads(res.stdout.strip().splitlines()[-1])
    assert len(codes) == len(list(corpus.glob("*.toml"))) + 2
    assert {k: v for k, v in codes.items() if v != 2 and k not in ("propagation_demo", "kimmich2009")} == {}
    assert codes["propagation_demo"] == 0 and codes["kimmich2009"] == 0


def test_a_threaded_campaign_of_runs_too_fine_to_fit_records_them_failed(tmp_path):
    # Dispersing the step down to microseconds: each such run is refused by the checker and
    # recorded as failed, where it used to abort the whole `formflight mc` process.
    from formflight.montecarlo import read_runs, run_campaign

    data = {"kind": "propagation", "orbits": 1, "integrator": "rk4", "output_step_s": 60.0,
            "dynamics": {"step_s": 60.0},
            "montecarlo": {"root_seed": 1, "runs": 4, "dispersions": [
                {"parameter": "dynamics.step_s", "distribution": "uniform", "low": 1e-6, "high": 1e-6 + 1e-12,
                 "apply": "set"}]}}
    res = run_campaign(validate_scenario(data), tmp_path, threads=2)
    assert res.completed == 4 and res.failed == 4
    for r in read_runs(tmp_path):
        assert "dynamics.step_s" in r["error"] or "output_step_s" in r["error"], r["error"]


def test_result_files_reach_the_disk_before_the_rename(tmp_path, monkeypatch):
    import os

    from formflight.io.atomic import atomic_write_text

    calls = []
    real_fsync, real_replace = os.fsync, os.replace
    monkeypatch.setattr(os, "fsync", lambda fd: (calls.append(("fsync", os.path.isdir(f"/proc/self/fd/{fd}"))),
                                                 real_fsync(fd))[1])
    monkeypatch.setattr(os, "replace", lambda a, b: (calls.append(("replace", None)), real_replace(a, b))[1])
    atomic_write_text(tmp_path / "x.json", "{}")
    # The file's data, then the rename, then the folder's entry.
    assert calls == [("fsync", False), ("replace", None), ("fsync", True)]


def test_a_longer_record_period_decimates_the_same_run(tmp_path):
    # Two orbits at 650 km last 11730 s whether rounded to 5 s or to 30 s records, so the
    # decimated run is the same run: its rows are every sixth row of the full history, bit
    # for bit, and its summary (computed at every GNC step, not from the records) is equal.
    import pyarrow.parquet as pq
    from formflight.runners import run_scenario

    base = {"kind": "station_keeping", "orbits": 2, "deputy": {"initial": {"rel_pos_hill_y_m": 1000.0}},
            "navigation": {"mode": "hybrid"}}
    full = run_scenario(validate_scenario(base), tmp_path / "full", seed=4)
    dec = run_scenario(validate_scenario({**base, "gnc": {"record_period_s": 30.0}}), tmp_path / "dec", seed=4)
    h_full = pq.read_table(tmp_path / "full" / "history.parquet").to_pydict()
    h_dec = pq.read_table(tmp_path / "dec" / "history.parquet").to_pydict()
    assert len(h_dec["t_s"]) == 11730 // 30 and len(h_full["t_s"]) == 11730 // 5  # t = 0 up to the end, excluded
    for k in h_full:
        assert h_dec[k] == h_full[k][::6], k
    for k in ("rms_tracking_error_m", "max_tracking_error_m", "dv_m_s"):
        assert dec[k] == full[k], k
