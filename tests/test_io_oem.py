"""CCSDS OEM export: one file per spacecraft, read back by two independent readers (the
`oem` package, which enforces one object per file, and ccsds-ndm) and by a minimal KVN
parser written from CCSDS 502.0-B-2 section 5, for every result kind, to 1 mm; a new
segment at each impulse, whose velocity jump matches the impulses the guidance table
records; Hermite interpolation between kept samples checked against the dropped ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import oem
import pytest
from astropy.time import Time, TimeDelta
from ccsds_ndm.ndm_io import NdmIo
from formflight.cli.main import app
from formflight.io.atomic import current_umask
from formflight.io.epochs import tai_seconds, utc_iso
from formflight.io.results import read_ephemerides, read_json
from formflight.io.tables import read_table
from formflight.scenario.loader import builtin_text
from oem_runs import run_and_export_oem
from typer.testing import CliRunner

EPOCH = "2010-06-01T12:00:00"


def parse_oem_kvn(text: str) -> list[dict]:
    """Minimal OEM KVN reader: segments of META_START..META_STOP key = value lines followed
    by data lines `EPOCH X Y Z X_DOT Y_DOT Z_DOT` (km, km/s); COMMENT and blank lines skipped."""
    segments: list[dict] = []
    meta: dict | None = None
    in_meta = False
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("COMMENT"):
            continue
        if line == "META_START":
            meta, in_meta = {}, True
            segments.append({"meta": meta, "epochs": [], "states": []})
            continue
        if line == "META_STOP":
            in_meta = False
            continue
        if in_meta:
            key, _, value = line.partition("=")
            meta[key.strip()] = value.strip()
            continue
        if not segments or "=" in line:
            continue  # header keys
        fields = line.split()
        if len(fields) not in (7, 10):
            raise ValueError(f"bad data line: {line!r}")
        segments[-1]["epochs"].append(fields[0])
        segments[-1]["states"].append([float(v) for v in fields[1:7]])
    return segments


def mission_text() -> str:
    text = builtin_text("canx45")
    head = text[: text.index("[[phases]]")].replace('mode = "hybrid"', 'mode = "perfect"')
    head = head.replace('epoch = "2010-01-01T00:00:00"', f'epoch = "{EPOCH}"')
    assert f'epoch = "{EPOCH}"' in head
    return head + (
        '[[phases]]\nkind = "separation"\nname = "Separation"\ndv_each_m_s = 0.08\nalong_track_m_s = 0.026\n'
        'coast_orbits = 1.0\ntransfer_orbits = 1.0\noptimize = false\n\n'
        '[[phases]]\nkind = "formation"\nname = "ATO"\norbits = 1\n[phases.formation]\nkind = "ato"\n'
        'separation_m = 1000.0\n')


def scenario_text(kind: str) -> str:
    if kind == "propagation":
        return (f'schema_version = 1\nkind = "propagation"\nname = "oem"\nepoch_utc = "{EPOCH}"\n'
                'orbits = 1\nintegrator = "dop853"\noutput_step_s = 7.3\n'
                '[[deputies]]\nname = "deputy"\nrel_pos_hill_y_m = -500.0\nrel_pos_hill_x_m = 12.5\n')
    if kind == "station_keeping":
        text = builtin_text("sk_pco100")
        return text.replace("orbits = 50", "orbits = 2").replace("schema_version = 1",
                                                                  f'schema_version = 1\nepoch_utc = "{EPOCH}"', 1)
    if kind == "mission":
        return mission_text()
    text = builtin_text("kimmich2009")
    return text.replace("schema_version = 1", f'schema_version = 1\nepoch_utc = "{EPOCH}"', 1)


KINDS = ("propagation", "station_keeping", "mission", "cluster")


@pytest.fixture(scope="module", params=KINDS)
def exported(request, tmp_path_factory):
    kind = request.param
    run_dir, _ = run_and_export_oem(tmp_path_factory.mktemp(f"oem_{kind}"), scenario_text(kind))
    assert read_json(run_dir / "manifest.json")["scenario"]["epoch"] == EPOCH
    return kind, run_dir


def expected_segments(run_dir: Path, name: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """(t_s, states) of each segment, built from the Parquet ephemeris and, for the cluster,
    the impulses of guidance.parquet (written separately from the ephemeris)."""
    t, states = read_ephemerides(run_dir)
    x = states[name]
    dv = np.zeros((len(t), 3))
    if (run_dir / "guidance.parquet").is_file():
        g = read_table(run_dir / "guidance.parquet")
        if f"{name}_dv_eci_x_m_s" in g:
            dv = np.column_stack([g[f"{name}_dv_eci_{a}_m_s"] for a in "xyz"])
    cuts = [k for k in range(len(t) - 1) if np.any(dv[k] != 0)]
    segs = []
    if not cuts or cuts[0] > 0:
        end = cuts[0] if cuts else len(t) - 1
        segs.append((t[:end + 1], x[:end + 1].copy()))
    for i, c in enumerate(cuts):
        end = cuts[i + 1] if i + 1 < len(cuts) else len(t) - 1
        seg = x[c:end + 1].copy()
        seg[0, 3:] += dv[c]  # the state just after the impulse
        segs.append((t[c:end + 1], seg))
    return segs


def test_one_file_per_spacecraft_read_by_oem_and_ccsds_ndm_to_a_millimetre(exported):
    kind, run_dir = exported
    _, states = read_ephemerides(run_dir)
    t0 = Time(EPOCH, scale="utc")
    for name in states:
        path = run_dir / f"ephemeris_{name}.oem"
        want = expected_segments(run_dir, name)
        # Reader 1: the `oem` package (refuses more than one object per file).
        segs = list(oem.OrbitEphemerisMessage.open(path))
        assert len(segs) == len(want), (kind, name)
        for seg, (tw, xw) in zip(segs, want):
            assert seg.metadata["OBJECT_NAME"] == name.upper() and seg.metadata["TIME_SYSTEM"] == "UTC"
            assert seg.metadata["INTERPOLATION"] == "HERMITE"
            assert seg.metadata["REF_FRAME"] == "EME2000"  # elements (or a cluster): the default
            sv = list(seg.states)
            pos = np.array([s.position for s in sv]) * 1000.0
            vel = np.array([s.velocity for s in sv]) * 1000.0
            assert np.max(np.abs(pos - xw[:, :3])) < 1e-3
            assert np.max(np.abs(vel - xw[:, 3:])) < 1e-6
            dt = np.array([(s.epoch - t0).to_value("s") for s in sv])
            assert np.max(np.abs(dt - tw)) < 1e-6  # astropy's own UTC arithmetic
        # Reader 2: ccsds-ndm.
        msg = NdmIo().from_path(path)
        got = [np.array([[v.x.value, v.y.value, v.z.value, v.x_dot.value, v.y_dot.value, v.z_dot.value]
                         for v in s.data.state_vector]) * 1000.0 for s in msg.body.segment]
        assert len(got) == len(want)
        for g, (_, xw) in zip(got, want):
            assert np.max(np.abs(g[:, :3] - xw[:, :3])) < 1e-3 and np.max(np.abs(g[:, 3:] - xw[:, 3:])) < 1e-6
        # Reader 3: the KVN parser above.
        kvn = parse_oem_kvn(path.read_text())
        assert {s["meta"]["OBJECT_NAME"] for s in kvn} == {name.upper()}
        assert path.stat().st_mode & 0o777 == 0o666 & ~current_umask()


# Impulses are flown by the cluster kind only (the other kinds fly finite burns).
@pytest.mark.parametrize("exported", ["cluster"], indirect=True)
def test_cluster_oem_breaks_at_every_impulse(exported):
    kind, run_dir = exported
    g = read_table(run_dir / "guidance.parquet")
    t = g["t_s"]
    for name in ("chaser1", "chaser2"):
        dv = np.column_stack([g[f"{name}_dv_eci_{a}_m_s"] for a in "xyz"])
        impulse_t = t[:-1][np.any(dv[:-1] != 0, axis=1)]
        assert len(impulse_t) > 100
        segs = list(oem.OrbitEphemerisMessage.open(run_dir / f"ephemeris_{name}.oem"))
        starts = [(s.span[0] - Time(EPOCH, scale="utc")).to_value("s") for s in segs]
        # Segment k + 1 starts at impulse k (the first impulse is at t = 0, before any coast).
        assert np.allclose(starts[1:] if impulse_t[0] > 0 else starts, impulse_t, atol=1e-6)
        for a, b in zip(segs[:-1], segs[1:]):
            end, beg = list(a.states)[-1], list(b.states)[0]
            assert abs((end.epoch - beg.epoch).to_value("s")) < 1e-6
            assert np.max(np.abs(end.position - beg.position)) * 1000.0 < 1e-3
            k = int(np.argmin(np.abs(t - (beg.epoch - Time(EPOCH, scale="utc")).to_value("s"))))
            assert np.allclose((beg.velocity - end.velocity) * 1000.0, dv[k], atol=1e-9)
    # The lead never maneuvers: one segment.
    assert len(list(oem.OrbitEphemerisMessage.open(run_dir / "ephemeris_lead.oem"))) == 1


def test_hermite_interpolation_between_kept_samples_matches_the_dropped_ones(tmp_path):
    run_dir = tmp_path / "run"
    (tmp_path / "s.toml").write_text(scenario_text("propagation"))
    assert CliRunner().invoke(app, ["run", str(tmp_path / "s.toml"), "--out", str(run_dir)]).exit_code == 0
    res = CliRunner().invoke(app, ["export-oem", str(run_dir), "--spacecraft", "chief", "--step-s", "14.6",
                                   "--out", str(tmp_path / "chief.oem")])
    assert res.exit_code == 0, res.stdout + res.stderr
    msg = oem.OrbitEphemerisMessage.open(tmp_path / "chief.oem")
    t, states = read_ephemerides(run_dir)
    kept = list(list(msg)[0].states)
    assert len(kept) == (len(t) - 1) // 2 + 1 + ((len(t) - 1) % 2)
    dropped = np.arange(1, len(t) - 1, 2)
    epochs = Time(EPOCH, scale="utc") + TimeDelta(t[dropped], format="sec")
    err = [np.linalg.norm(msg(e).position * 1000.0 - states["chief"][k, :3]) for e, k in zip(epochs, dropped)]
    assert 1e-7 < max(err) < 1e-3  # an interpolation, not the samples themselves


def test_window_and_one_spacecraft(tmp_path):
    run_dir = tmp_path / "run"
    (tmp_path / "s.toml").write_text(scenario_text("propagation"))
    assert CliRunner().invoke(app, ["run", str(tmp_path / "s.toml"), "--out", str(run_dir)]).exit_code == 0
    res = CliRunner().invoke(app, ["export-oem", str(run_dir), "--spacecraft", "deputy", "--start", "73",
                                   "--stop", "2010-06-01T12:10:00", "--out", str(tmp_path / "w")])
    assert res.exit_code == 0, res.stdout + res.stderr
    assert [p.name for p in (tmp_path / "w").iterdir()] == ["ephemeris_deputy.oem"]
    seg = list(oem.OrbitEphemerisMessage.open(tmp_path / "w" / "ephemeris_deputy.oem"))[0]
    t, _ = read_ephemerides(run_dir)
    inside = t[(t >= 73 - 1e-9) & (t <= 600 + 1e-9)]
    sv = list(seg.states)
    assert len(sv) == len(inside)
    assert abs((sv[0].epoch - Time(EPOCH, scale="utc")).to_value("s") - inside[0]) < 1e-6


@pytest.mark.parametrize("args, word", [
    (["--spacecraft", "nobody"], "--spacecraft"),
    (["--step-s", "5"], "--step-s"),
    (["--start", "yesterday"], "--start"),
    (["--start", "600", "--stop", "10"], "--stop"),
    (["--degree", "4"], "--degree"),
    (["--out", "x.oem"], "--out"),
])
def test_bad_export_options_name_the_flag(args, word, tmp_path):
    run_dir = tmp_path / "run"
    (tmp_path / "s.toml").write_text(scenario_text("propagation"))
    assert CliRunner().invoke(app, ["run", str(tmp_path / "s.toml"), "--out", str(run_dir)]).exit_code == 0
    res = CliRunner().invoke(app, ["export-oem", str(run_dir), *args])
    assert res.exit_code == 2
    assert word in res.stderr and "Traceback" not in res.stderr


def test_utc_labels_carry_nanoseconds_and_tai_matches_erfa():
    import erfa

    assert utc_iso("2010-01-01T00:00:00", [0.0, 86399.9999999996, 61.25]) == [
        "2010-01-01T00:00:00.000000000", "2010-01-02T00:00:00.000000000", "2010-01-01T00:01:01.250000000"]
    for epoch, (y, m, d) in (("2010-06-01T12:00:00", (2010, 6, 1)), ("2017-03-04T00:00:00Z", (2017, 3, 4)),
                             ("1999-01-01T00:00:00", (1999, 1, 1))):
        dat = erfa.dat(y, m, d, 0.5)
        # erfa: UTC -> TAI as two-part Julian dates; TAI seconds since 1958-01-01 TAI.
        jd1, jd2 = erfa.dtf2d("UTC", y, m, d, int(epoch[11:13]), 0, 0.0)
        tai1, tai2 = erfa.utctai(jd1, jd2)
        want = ((tai1 - 2436204.5) + tai2) * 86400.0
        assert tai_seconds(epoch, np.array([0.0]))[0] == pytest.approx(want, abs=1e-5), (epoch, dat)


def test_export_of_a_non_results_dir_fails_cleanly(tmp_path: Path):
    res = CliRunner().invoke(app, ["export-oem", str(tmp_path)])
    assert res.exit_code == 2
    assert "ephemeris.parquet" in res.stderr and "Traceback" not in res.stderr


@pytest.mark.parametrize("system", ["TAI", "TT", "TDB", "GPS"])
def test_epochs_in_the_chosen_time_system(system, tmp_path):
    # The same states, their epochs written in another scale: read back by `oem` (astropy
    # Time in that scale) and set against astropy's own conversion of the UTC epoch + t_s
    # (t_s counts TAI seconds); GPS, which astropy has no scale for, as TAI - 19 s.
    run_dir = tmp_path / "run"
    (tmp_path / "s.toml").write_text(scenario_text("propagation"))
    assert CliRunner().invoke(app, ["run", str(tmp_path / "s.toml"), "--out", str(run_dir)]).exit_code == 0
    res = CliRunner().invoke(app, ["export-oem", str(run_dir), "--spacecraft", "chief", "--time-system", system,
                                   "--out", str(tmp_path / "o.oem")])
    assert res.exit_code == 0, res.stdout + res.stderr
    text = (tmp_path / "o.oem").read_text()
    segs = parse_oem_kvn(text)
    assert all(s["meta"]["TIME_SYSTEM"] == system for s in segs)
    t, states = read_ephemerides(run_dir)
    epochs = [e for s in segs for e in s["epochs"]]
    assert len(epochs) == len(t)
    truth = Time(EPOCH, scale="utc").tai + TimeDelta(t, format="sec")
    if system == "GPS":
        got = Time(epochs, scale="tai", precision=9) + TimeDelta(19.0, format="sec")
        np.testing.assert_allclose((got - truth).to_value("s"), 0.0, atol=1e-6)
    else:
        got = Time(epochs, scale=system.lower(), precision=9)
        # TDB: astropy's full ERFA series against the core's TDB - TT (a few us apart at most).
        np.testing.assert_allclose((got - truth).to_value("s"), 0.0, atol=1e-5 if system == "TDB" else 1e-6)
        seg = list(oem.OrbitEphemerisMessage.open(tmp_path / "o.oem"))[0]
        sv = list(seg.states)
        assert abs((sv[0].epoch - truth[0]).to_value("s")) < (1e-5 if system == "TDB" else 1e-6)
        np.testing.assert_allclose(np.array([s.position for s in sv]) * 1e3, states["chief"][:, :3], atol=1e-3)


def test_an_unknown_time_system_names_the_flag(tmp_path):
    run_dir = tmp_path / "run"
    (tmp_path / "s.toml").write_text(scenario_text("propagation"))
    assert CliRunner().invoke(app, ["run", str(tmp_path / "s.toml"), "--out", str(run_dir)]).exit_code == 0
    res = CliRunner().invoke(app, ["export-oem", str(run_dir), "--time-system", "GMT"])
    assert res.exit_code == 2 and "--time-system = 'GMT': allowed: one of UTC, TAI, TT, GPS, TDB" in res.stderr
    assert "Traceback" not in res.stderr
