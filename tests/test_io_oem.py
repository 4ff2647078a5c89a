"""CCSDS OEM export: written through ccsds-ndm, read back by an independent KVN parser
(below, written from CCSDS 502.0-B-2 section 5) and by ccsds-ndm, compared to 1 mm."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest
from formflight.cli.main import app
from formflight.io.oem import epoch_string
from formflight.io.results import read_ephemerides
from oem_runs import run_and_export_oem
from typer.testing import CliRunner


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


def seconds_since(epoch0: str, stamp: str) -> float:
    def split(s):
        whole, _, frac = s.partition(".")
        dt = datetime.strptime(whole, "%Y-%m-%dT%H:%M:%S").replace(tzinfo=UTC)
        return dt, int(frac.ljust(9, "0")[:9]) if frac else 0
    d0, n0 = split(epoch0)
    d1, n1 = split(stamp)
    return (d1 - d0).total_seconds() + (n1 - n0) * 1e-9


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    return run_and_export_oem(tmp_path_factory.mktemp("oem"),
                              'schema_version = 1\nkind = "propagation"\nname = "oem"\nepoch_utc = "2010-06-01T12:00:00"\n'
                              'orbits = 1\nintegrator = "dop853"\noutput_step_s = 7.3\n'
                              '[[deputies]]\nname = "deputy"\nrel_pos_hill_y_m = -500.0\nrel_pos_hill_x_m = 12.5\n')


def test_independent_reader_gets_states_back_to_a_millimetre(exported):
    run_dir, text = exported
    t, states = read_ephemerides(run_dir)
    segs = parse_oem_kvn(text)
    assert [s["meta"]["OBJECT_NAME"] for s in segs] == ["CHIEF", "DEPUTY"]
    for seg, name in zip(segs, ("chief", "deputy")):
        assert seg["meta"]["CENTER_NAME"] == "EARTH" and seg["meta"]["TIME_SYSTEM"] == "UTC"
        got = np.array(seg["states"]) * 1000.0  # km -> m
        truth = states[name]
        assert got.shape == truth.shape
        assert np.max(np.abs(got[:, :3] - truth[:, :3])) < 1e-3
        assert np.max(np.abs(got[:, 3:] - truth[:, 3:])) < 1e-6
        dt = np.array([seconds_since("2010-06-01T12:00:00", e) for e in seg["epochs"]])
        # A 1 mm position budget at 7.5 km/s needs the epochs right to ~0.1 us.
        assert np.max(np.abs(dt - t)) < 1e-7


def test_ccsds_ndm_reads_it_back_too(exported):
    from ccsds_ndm.ndm_io import NdmIo

    run_dir, text = exported
    t, states = read_ephemerides(run_dir)
    oem = NdmIo().from_string(text)
    segs = oem.body.segment
    assert len(segs) == 2
    sv = segs[1].data.state_vector
    got = np.array([[v.x.value, v.y.value, v.z.value] for v in sv]) * 1000.0
    assert np.max(np.abs(got - states["deputy"][:, :3])) < 1e-3


def test_epoch_string_carries_nanoseconds():
    e = datetime(2010, 1, 1, tzinfo=UTC)
    assert epoch_string(e, 0.0) == "2010-01-01T00:00:00.000000000"
    assert epoch_string(e, 86399.9999999996) == "2010-01-02T00:00:00.000000000"
    assert epoch_string(e, 61.25) == "2010-01-01T00:01:01.250000000"


def test_export_of_a_non_results_dir_fails_cleanly(tmp_path: Path):
    res = CliRunner().invoke(app, ["export-oem", str(tmp_path)])
    assert res.exit_code == 2
    assert "ephemeris.parquet" in res.stderr and "Traceback" not in res.stderr
