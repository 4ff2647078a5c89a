"""Initial conditions from the real world: a chief from a TLE agrees with sgp4 + astropy's
independent TEME -> GCRS conversion at the start epoch to 1 m (validation/tle/README.md);
from a Cartesian GCRF state, an OEM or an OPM it starts exactly there; a chief without an
orbit, or with two, is an error naming the key."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from formflight.io.results import read_ephemerides, read_json
from formflight.runners import run_scenario
from formflight.scenario import ScenarioError, loads_scenario

L1 = "1 25544U 98067A   19343.69339541  .00001764  00000-0  38792-4 0  9991"
L2 = "2 25544  51.6439 211.2001 0007417  17.6667  85.6398 15.50103472202482"
START = "2019-12-09T18:00:00"


def astropy_gcrs(epoch: str) -> np.ndarray:
    """sgp4's TEME state at `epoch`, taken to GCRS by astropy (TEME -> ITRS -> GCRS)."""
    import astropy.units as u
    from astropy.coordinates import GCRS, TEME, CartesianDifferential, CartesianRepresentation
    from astropy.time import Time
    from astropy.utils import iers
    from sgp4.api import Satrec

    iers.conf.auto_download = False
    t = Time(epoch, scale="utc")
    err, r, v = Satrec.twoline2rv(L1, L2).sgp4(t.jd1, t.jd2)
    assert err == 0
    rep = CartesianRepresentation(np.array(r) * u.km, differentials=CartesianDifferential(np.array(v) * u.km / u.s))
    g = TEME(rep, obstime=t).transform_to(GCRS(obstime=t))
    return np.concatenate([g.cartesian.xyz.to_value(u.m), g.cartesian.differentials["s"].d_xyz.to_value(u.m / u.s)])


def propagation(chief_toml: str, epoch: str | None = START) -> str:
    head = 'schema_version = 1\nkind = "propagation"\norbits = 1\noutput_step_s = 60.0\n'
    if epoch is not None:
        head += f'epoch_utc = "{epoch}"\n'
    return head + '[dynamics]\nstep_s = 10.0\n' + chief_toml


TLE_CHIEF = f'[chief.tle]\nline1 = "{L1}"\nline2 = "{L2}"\n'


def test_a_tle_start_agrees_with_sgp4_and_astropy_to_a_metre(tmp_path):
    model = loads_scenario(propagation(TLE_CHIEF))
    run_scenario(model, tmp_path, seed=0)
    _, st = read_ephemerides(tmp_path)
    want = astropy_gcrs(START)
    assert np.linalg.norm(st["chief"][0, :3] - want[:3]) < 1.0
    assert np.linalg.norm(st["chief"][0, 3:] - want[3:]) < 1e-3
    man = read_json(tmp_path / "manifest.json")
    assert man["chief_start"]["source"] == "tle" and man["chief_start"]["frame"] == "GCRF"
    assert man["chief_start"]["inc_deg"] == pytest.approx(51.64, abs=0.1)  # the TLE's inclination


def test_the_rotation_alone_matches_astropy_at_several_epochs():
    from formflight.teme import tle_state_gcrf

    for epoch in ("2019-12-09T16:38:29.363", "2019-12-10T03:00:00", "2019-12-20T12:00:00"):
        x = tle_state_gcrf(L1, L2, epoch)
        want = astropy_gcrs(epoch)
        assert np.linalg.norm(x[:3] - want[:3]) < 1.0 and np.linalg.norm(x[3:] - want[3:]) < 1e-3


def test_tle_epoch_and_checksums():
    from formflight.teme import tle_checksum_ok, tle_epoch_utc

    # Day 343.69339541 of 2019 = 9 December, 16:38:29.363 UTC.
    assert tle_epoch_utc(L1, L2).startswith("2019-12-09T16:38:29.36")
    assert tle_checksum_ok(L1) and tle_checksum_ok(L2)
    assert not tle_checksum_ok(L1[:68] + "0")


def test_a_gcrf_state_start_is_exact(tmp_path):
    x = astropy_gcrs(START)
    keys = ("pos_gcrf_x_m", "pos_gcrf_y_m", "pos_gcrf_z_m", "vel_gcrf_x_m_s", "vel_gcrf_y_m_s", "vel_gcrf_z_m_s")
    body = "[chief.gcrf]\n" + "".join(f"{k} = {float(v)!r}\n" for k, v in zip(keys, x)) + f'epoch_utc = "{START}Z"\n'
    run_scenario(loads_scenario(propagation(body)), tmp_path, seed=0)
    _, st = read_ephemerides(tmp_path)
    # Through osculating elements and back: the same state to far below a millimetre.
    assert np.linalg.norm(st["chief"][0, :3] - x[:3]) < 1e-4
    assert np.linalg.norm(st["chief"][0, 3:] - x[3:]) < 1e-7


@pytest.mark.parametrize("kind", ["oem", "opm"])
def test_a_start_from_a_ccsds_file(kind, tmp_path):
    x = astropy_gcrs(START) / 1000.0
    state = " ".join(f"{v:.9f}" for v in x)
    if kind == "oem":
        text = ("CCSDS_OEM_VERS = 2.0\nCREATION_DATE = 2020-01-01T00:00:00\nORIGINATOR = test\n\nMETA_START\n"
                "OBJECT_NAME = ISS\nOBJECT_ID = 1998-067A\nCENTER_NAME = EARTH\nREF_FRAME = GCRF\n"
                "TIME_SYSTEM = UTC\nSTART_TIME = 2019-12-09T17:59:00\nSTOP_TIME = 2019-12-09T18:00:00\n"
                "META_STOP\n\n2019-12-09T17:59:00.000 6000 0 3000 0 7 0\n"
                f"2019-12-09T18:00:00.000 {state}\n")
    else:
        keys = ("X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT")
        text = ("CCSDS_OPM_VERS = 2.0\nCREATION_DATE = 2020-01-01T00:00:00\nORIGINATOR = test\n"
                "OBJECT_NAME = ISS\nOBJECT_ID = 1998-067A\nCENTER_NAME = EARTH\nREF_FRAME = GCRF\n"
                "TIME_SYSTEM = UTC\nEPOCH = 2019-12-09T18:00:00.000\n"
                + "".join(f"{k} = {v:.9f} [km]\n" for k, v in zip(keys, x)))
    f = tmp_path / f"start.{kind}"
    f.write_text(text)
    out = tmp_path / "run"
    run_scenario(loads_scenario(propagation(f'[chief.ndm]\nfile = "{f}"\n')), out, seed=0)
    _, st = read_ephemerides(out)
    assert np.linalg.norm(st["chief"][0, :3] - x[:3] * 1000.0) < 1e-3


def test_an_oem_written_by_formflight_starts_a_new_scenario(tmp_path):
    # Round trip: export-oem of one run is the start of the next, at a later epoch.
    from formflight.io.oem import export_oem

    first = tmp_path / "a"
    run_scenario(loads_scenario(propagation(TLE_CHIEF)), first, seed=0)
    (path,) = export_oem(first, spacecraft="chief")
    assert "REF_FRAME = GCRF" in path.read_text()  # the realisation the TLE start was given in
    t, st = read_ephemerides(first)
    later = "2019-12-09T18:30:00"
    k = int(np.flatnonzero(np.isclose(t, 1800.0))[0])
    second = tmp_path / "b"
    run_scenario(loads_scenario(propagation(f'[chief.ndm]\nfile = "{path}"\n', epoch=later)), second, seed=0)
    _, st2 = read_ephemerides(second)
    assert np.linalg.norm(st2["chief"][0, :3] - st["chief"][k, :3]) < 1e-3


@pytest.mark.parametrize("chief, epoch, path, word", [
    ("[chief]\ne = 0.01\n", START, "chief.altitude_m", "the chief's orbit"),
    ("[chief]\naltitude_m = 5e5\n" + TLE_CHIEF, START, "chief.tle", "only one of"),
    ("[chief]\ninc_deg = 40.0\n" + TLE_CHIEF, START, "chief.inc_deg", "no element keys"),
    (TLE_CHIEF, None, "epoch", "required with chief.tle"),
    (TLE_CHIEF, "2020-06-01T00:00:00", "epoch", "within 30 days"),
    (TLE_CHIEF.replace("9991", "9990"), START, "chief.tle.line1", "checksum"),
    ('[chief.gcrf]\npos_gcrf_x_m = 7e6\npos_gcrf_y_m = 0.0\npos_gcrf_z_m = 0.0\nvel_gcrf_x_m_s = 0.0\n'
     'vel_gcrf_y_m_s = 7.5e3\nvel_gcrf_z_m_s = 0.0\nepoch_utc = "2019-12-09T18:00:01"\n', START,
     "chief.gcrf.epoch_utc", "the scenario's epoch"),
    ('[chief.gcrf]\npos_gcrf_x_m = 6.4e6\npos_gcrf_y_m = 0.0\npos_gcrf_z_m = 0.0\nvel_gcrf_x_m_s = 0.0\n'
     'vel_gcrf_y_m_s = 7.0e3\nvel_gcrf_z_m_s = 0.0\n', START, "chief.gcrf", "perigee altitude"),
    ('[chief.ndm]\nfile = "/nonexistent/x.oem"\n', START, "chief.ndm", "cannot be read"),
])
def test_bad_chiefs_name_the_key(chief, epoch, path, word):
    with pytest.raises(ScenarioError) as info:
        loads_scenario(propagation(chief, epoch=epoch))
    lines = str(info.value).splitlines()
    assert any(ln.startswith(f"{path}: ") and word in ln for ln in lines), lines


def test_omitting_the_chief_table_is_the_documented_default_and_the_manifest_says_so(tmp_path):
    run_scenario(loads_scenario(propagation("", epoch=None)), tmp_path, seed=0)
    man = json.loads(Path(tmp_path / "manifest.json").read_text())
    assert man["scenario"]["chief"]["altitude_m"] == 650e3
    assert man["chief_start"]["a_m"] == pytest.approx(6378136.3 + 650e3, abs=1e-3)
