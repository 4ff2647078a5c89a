"""Absolute time: scenario epochs in UTC/TAI/TT/GPS/TDB, UTC labels across the 2016-12-31
leap second (IERS Bulletin C 52: 23:59:60 inserted, TAI - UTC 36 s -> 37 s), checked against
that published fact and against ERFA's own UTC (pyerfa), and the environment samples against
ERFA's c2t06a."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta
from pathlib import Path

import erfa
import numpy as np
import pytest
from formflight import timescales
from formflight.io.results import read_ephemerides
from formflight.scenario.loader import ScenarioError, validate_scenario
from oem_runs import run_and_export_oem

ROOT = Path(__file__).resolve().parents[1]
FINALS = ROOT / "validation" / "erfa" / "finals2000A_2016-06_2017-06.txt"
MAS = np.pi / (180 * 3600 * 1000)


def erfa_utc_label(epoch_utc: str, t_s: float) -> str:
    """ERFA: UTC epoch -> TAI, + t_s SI seconds, -> UTC calendar text (9 decimals)."""
    date, time = epoch_utc.split("T")
    y, mo, d = (int(v) for v in date.split("-"))
    h, mi, s = time.split(":")
    u1, u2 = erfa.dtf2d("UTC", y, mo, d, int(h), int(mi), float(s))
    a1, a2 = erfa.utctai(u1, u2)
    whole, frac = divmod(t_s, 1.0)
    b1, b2 = erfa.taiutc(a1, a2 + whole / 86400.0 + frac / 86400.0)
    y, mo, d, hmsf = erfa.d2dtf("UTC", 9, b1, b2)
    return f"{y:04d}-{mo:02d}-{d:02d}T{hmsf[0]:02d}:{hmsf[1]:02d}:{hmsf[2]:02d}.{hmsf[3]:09d}"


def test_labels_across_the_2016_leap_second():
    t = np.arange(0.0, 20.0, 0.5)
    labels = timescales.utc_labels("2016-12-31T23:59:50", "UTC", t)
    assert labels[20] == "2016-12-31T23:59:60.000000000"  # t = 10 s
    assert labels[21] == "2016-12-31T23:59:60.500000000"
    assert labels[22] == "2017-01-01T00:00:00.000000000"  # t = 11 s: one second inserted
    assert labels == [erfa_utc_label("2016-12-31T23:59:50", float(x)) for x in t]
    assert timescales.tai_labels("2016-12-31T23:59:50", "UTC", [11.0]) == ["2017-01-01T00:00:37.000000000"]
    assert timescales.seconds_between_utc("2016-12-31T23:59:59", "2017-01-01T00:00:00") == 2.0


@pytest.mark.parametrize("scale, epoch", [("TAI", "2017-01-01T00:00:00"),
                                          ("GPS", "2016-12-31T23:59:41"),
                                          ("TT", "2017-01-01T00:00:32.184")])
def test_epochs_in_other_scales(scale, epoch):
    # One instant, 2017-01-01T00:00:00 TAI, in three scales: GPS = TAI - 19 s, TT = TAI + 32.184 s.
    # 37 s later it is 00:00:37 TAI = 2017-01-01T00:00:00 UTC (TAI - UTC = 37 s).
    assert timescales.utc_labels(epoch, scale, [37.0]) == ["2017-01-01T00:00:00.000000000"]


@pytest.fixture(scope="module")
def leap_run(tmp_path_factory):
    return run_and_export_oem(tmp_path_factory.mktemp("leap"),
                              'schema_version = 1\nkind = "propagation"\nname = "leap"\nepoch = 2016-12-31T23:50:00Z\n'
                              'orbits = 1\nintegrator = "dop853"\noutput_step_s = 7.3\n'
                              '[[deputies]]\nname = "deputy"\nrel_pos_hill_y_m = -500.0\n')


def test_oem_places_every_state_after_the_leap_second_at_the_right_utc(leap_run):
    run_dir, text = leap_run
    t_s, _ = read_ephemerides(run_dir)
    stamps = [line.split()[0] for line in text.splitlines()
              if line[:4] in ("2016", "2017") and len(line.split()) >= 7]
    chief = stamps[: len(t_s)]
    assert len(chief) == len(t_s) and t_s[-1] > 3600
    start = datetime(2016, 12, 31, 23, 50, tzinfo=UTC)
    leap_t = 600.0  # 23:59:60 begins 600 s after the epoch
    for t, stamp in zip(t_s, chief):
        whole, ns = int(t // 1), int(round((t % 1) * 1e9))
        assert ns < 1_000_000_000
        if t < leap_t:
            clock = (start + timedelta(seconds=whole)).strftime("%Y-%m-%dT%H:%M:%S")
        elif t < leap_t + 1:
            clock = "2016-12-31T23:59:60"
        else:  # one second was inserted: the clock reads t - 1 s past the epoch
            clock = (start + timedelta(seconds=whole - 1)).strftime("%Y-%m-%dT%H:%M:%S")
        assert stamp == f"{clock}.{ns:09d}", (t, stamp)
        assert stamp == erfa_utc_label("2016-12-31T23:50:00", float(t))


def base(**extra):
    return {"schema_version": 1, "kind": "propagation", "orbits": 1, **extra}


@pytest.mark.parametrize("keys, path, words", [
    ({"epoch": "2024-02-30T00:00:00"}, "epoch", "real calendar date"),
    ({"epoch": "2017-06-30T23:59:60"}, "epoch", "only at a leap second"),
    ({"epoch": "2016-12-31T23:59:60", "time_scale": "TAI"}, "epoch", "only in UTC"),
    ({"epoch": "2016-12-31"}, "epoch", "ISO 8601"),
    ({"time_scale": "UT1"}, "time_scale", "one of"),
    ({"eop_file": "/nonexistent/finals2000A.all"}, "eop_file", "existing IERS finals2000A file"),
    ({"epoch": "2018-01-01T00:00:00", "eop_file": str(FINALS)}, "eop_file", "must lie inside eop_file"),
])
def test_bad_epochs_are_refused_naming_the_key(keys, path, words):
    with pytest.raises(ScenarioError) as err:
        validate_scenario(base(**keys))
    lines = str(err.value).splitlines()
    assert any(line.startswith(f"{path}: ") and words in line for line in lines), lines


def test_epoch_forms_accepted():
    m = validate_scenario(base(epoch=datetime(2016, 12, 31, 23, 59, 50, tzinfo=UTC)))
    assert (m.epoch, m.time_scale) == ("2016-12-31T23:59:50", "UTC")
    assert validate_scenario(base(epoch="2016-12-31T23:59:60")).epoch == "2016-12-31T23:59:60"
    assert validate_scenario(base(epoch="2017-01-01T00:00:00", eop_file=str(FINALS))).eop_file == str(FINALS)
    # The older key still reads as a UTC epoch.
    old = validate_scenario(base(epoch_utc="2010-06-01T12:00:00"))
    assert (old.epoch, old.time_scale) == ("2010-06-01T12:00:00", "UTC")


def test_environment_samples_match_erfa_c2t06a():
    # Zero EOP (UT1 = UTC, no polar motion): ERFA's one-call GCRS->ITRS, IAU 2006/2000A.
    t = np.array([0.0, 3600.0, 86400.0 * 3 + 0.25])
    env = timescales.environment("2020-03-01T06:00:00", "UTC", t)
    u1, u2 = erfa.dtf2d("UTC", 2020, 3, 1, 6, 0, 0.0)
    a1, a2 = erfa.utctai(u1, u2)
    for k, ti in enumerate(t):
        tt1, tt2 = erfa.taitt(a1, a2 + ti / 86400.0)
        b1, b2 = erfa.taiutc(a1, a2 + ti / 86400.0)
        ref = erfa.c2t06a(tt1, tt2, b1, b2, 0.0, 0.0)
        r = env["itrf_from_gcrf"][k] @ ref.T
        angle = np.arcsin(0.5 * np.linalg.norm([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]))
        assert angle / MAS < 1.0
        assert np.linalg.norm(env["earth_rate_itrf_rad_s"][k] - [0, 0, 7.292115146706979e-5]) < 1e-15
