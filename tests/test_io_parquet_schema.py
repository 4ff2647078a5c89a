"""Result Parquet files as other tools open them: pandas and polars see `t_s` first, a UTC
timestamp column equal to the scenario epoch + t_s, real bool/int dtypes and the units and
frames of every column; files get the umask's mode (0644 under the usual 022) and no
temporary file is left behind."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from datetime import UTC, datetime, timedelta

import numpy as np
import pandas as pd
import polars as pl
import pyarrow.parquet as pq
import pytest
from formflight.io.schema import frame_of, unit_of
from formflight.runners import run_scenario
from formflight.scenario import load_scenario

EPOCH = "2016-06-30T22:00:00"


@pytest.fixture(scope="module")
def sk_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("sk")
    base = load_scenario("sk_pco100")
    model = base.model_copy(update={"orbits": 2, "epoch": EPOCH})
    run_scenario(model, out, seed=3)
    return out




def test_pandas_sees_t_s_first_a_utc_timestamp_and_real_dtypes(sk_run):
    df = pd.read_parquet(sk_run / "history.parquet")
    assert list(df.columns[:3]) == ["t_s", "epoch_utc", "epoch_tai_s"]
    assert str(df["epoch_utc"].dtype) == "datetime64[ns, UTC]"
    start = datetime.fromisoformat(EPOCH).replace(tzinfo=UTC)
    # Independent: datetime arithmetic on whole seconds (t_s is a multiple of 5 s here).
    for i in (0, 1, len(df) // 2, len(df) - 1):
        want = start + timedelta(seconds=float(df["t_s"].iloc[i]))
        assert df["epoch_utc"].iloc[i].to_pydatetime() == want
    # TAI - UTC was 36 s on 2016-06-30 (IERS Bulletin C 51); TAI seconds count from 1958.
    tai0 = (start.replace(tzinfo=None) - datetime(1958, 1, 1)).total_seconds() + 36.0
    assert np.allclose(df["epoch_tai_s"] - df["t_s"], tai0, rtol=0, atol=1e-6)
    assert df["gps_available"].dtype == bool and df["thrusting"].dtype == bool
    assert df["thrusting"].any() and not df["thrusting"].all()
    f = pd.read_parquet(sk_run / "firings.parquet")
    assert f["phase_index"].dtype == np.int64


def test_polars_sees_the_timestamp_and_the_units(sk_run):
    df = pl.read_parquet(sk_run / "history.parquet")
    assert df.columns[0] == "t_s"
    assert df.schema["epoch_utc"] == pl.Datetime("ns", "UTC")
    assert df.schema["thrusting"] == pl.Boolean
    meta = pl.read_parquet_metadata(sk_run / "history.parquet")
    units = json.loads(meta["units"])
    frames = json.loads(meta["frames_of_columns"])
    assert units["t_s"] == "s" and units["tracking_error_m"] == "m" and units["chief_vel_eci_x_m_s"] == "m/s"
    assert units["u_cmd_hill_x_m_s2"] == "m/s^2" and units["mass_kg"] == "kg"
    assert frames["chief_pos_eci_x_m"] == "eci" and frames["u_cmd_hill_x_m_s2"] == "hill"
    assert meta["epoch"] == EPOCH and meta["time_scale"] == "UTC"
    assert meta["epoch_utc"].startswith(EPOCH)
    assert set(units) == set(df.columns)


def test_every_field_carries_its_unit_in_the_arrow_schema(sk_run):
    for name in ("history.parquet", "ephemeris.parquet", "firings.parquet"):
        schema = pq.read_schema(sk_run / name)
        for field in schema:
            meta = {k.decode(): v.decode() for k, v in (field.metadata or {}).items()}
            assert meta["unit"] == unit_of(field.name), field.name
            if frame_of(field.name):
                assert meta["frame"] == frame_of(field.name)


@pytest.mark.parametrize("name, unit, frame", [
    ("chief_pos_eci_x_m", "m", "eci"), ("deputy_rel_vel_hill_z_m_s", "m/s", "hill"),
    ("u_cmd_hill_y_m_s2", "m/s^2", "hill"), ("point_mass_energy_change_j_kg", "J/kg", None),
    ("inc_deg", "deg", None), ("thrust_n", "N", None), ("nees", "1", None), ("on_time_s", "s", None),
])
def test_unit_and_frame_read_from_the_name(name, unit, frame):
    assert unit_of(name) == unit and frame_of(name) == frame


def test_files_get_the_umask_mode(sk_run):
    mask = os.umask(0o022)
    os.umask(mask)
    for p in sk_run.iterdir():
        assert p.stat().st_mode & 0o777 == 0o666 & ~mask, p.name
    assert not [p for p in sk_run.iterdir() if p.name.startswith(".")]


def test_a_stricter_umask_is_respected(tmp_path):
    code = ("import os; os.umask(0o027); from formflight.io.tables import write_table; import numpy as np; "
            f"write_table({str(tmp_path / 'x.parquet')!r}, {{'t_s': np.arange(3.0)}}); "
            f"from formflight.io.results import write_json; write_json({str(tmp_path / 'y.json')!r}, {{'a': 1}})")
    subprocess.run([sys.executable, "-c", code], check=True)
    assert (tmp_path / "x.parquet").stat().st_mode & 0o777 == 0o640
    assert (tmp_path / "y.json").stat().st_mode & 0o777 == 0o640
