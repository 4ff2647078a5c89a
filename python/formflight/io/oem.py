"""CCSDS Orbit Ephemeris Message (OEM 2.0, KVN) of the ECI ephemerides in a results
directory, written through the ccsds-ndm library: one segment per spacecraft."""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np

from formflight.io.atomic import atomic_write_text
from formflight.io.results import read_ephemerides, read_json


def _parse_epoch(epoch_utc: str) -> datetime:
    text = epoch_utc.rstrip("Z")
    try:
        dt = datetime.fromisoformat(text)
    except ValueError:
        raise ValueError(f"epoch_utc = {epoch_utc!r}: must be ISO 8601, YYYY-MM-DDThh:mm:ss[.fff]") from None
    return dt.replace(tzinfo=UTC) if dt.tzinfo is None else dt.astimezone(UTC)


def epoch_string(epoch: datetime, t_s: float) -> str:
    """Epoch + t_s as CCSDS ASCII time with nanoseconds: a microsecond format would move a
    LEO state by several millimetres (7.5 km/s x 1 us)."""
    whole = math.floor(t_s)
    frac_ns = int(round((t_s - whole) * 1e9))
    if frac_ns >= 1_000_000_000:
        whole += 1
        frac_ns -= 1_000_000_000
    base = epoch + timedelta(seconds=int(whole))
    frac_ns += base.microsecond * 1000
    carry, frac_ns = divmod(frac_ns, 1_000_000_000)
    base = base.replace(microsecond=0) + timedelta(seconds=carry)
    return base.strftime("%Y-%m-%dT%H:%M:%S") + f".{frac_ns:09d}"


def oem_text(t_s: np.ndarray, states: dict[str, np.ndarray], epoch_utc: str, originator: str = "formflight",
             comment: str = "") -> str:
    """OEM KVN text: states [m, m/s] in formflight's ECI frame become km and km/s."""
    from ccsds_ndm.mapping import NDMFileFormats
    from ccsds_ndm.models import ndmxml2
    from ccsds_ndm.models.ndmxml2.ndmxml_2_0_0_common_2_0 import (
        NdmHeader,
        PositionType,
        StateVectorAccType,
        VelocityType,
    )
    from ccsds_ndm.models.ndmxml2.ndmxml_2_0_0_oem_2_0 import (
        OemBody,
        OemData,
        OemMetadata,
        OemSegment,
    )
    from ccsds_ndm.ndm_io import NdmIo

    epoch = _parse_epoch(epoch_utc)
    times = [epoch_string(epoch, float(t)) for t in t_s]
    segments = []
    for name, st in states.items():
        st = np.asarray(st, dtype=float)
        if not np.all(np.isfinite(st)):
            raise ValueError(f"{name}: ephemeris holds NaN or infinite states; an OEM needs finite states")
        km = st / 1000.0
        vectors = [StateVectorAccType(epoch=times[i], x=PositionType(value=float(km[i, 0])),
                                      y=PositionType(value=float(km[i, 1])), z=PositionType(value=float(km[i, 2])),
                                      x_dot=VelocityType(value=float(km[i, 3])), y_dot=VelocityType(value=float(km[i, 4])),
                                      z_dot=VelocityType(value=float(km[i, 5])))
                   for i in range(len(times))]
        meta = OemMetadata(object_name=name.upper(), object_id=f"FORMFLIGHT-{name.upper()}", center_name="EARTH",
                           ref_frame="EME2000", time_system="UTC", start_time=times[0], stop_time=times[-1],
                           comment=["Inertial frame of the simulation (J2000-like, no precession or nutation)."])
        segments.append(OemSegment(metadata=meta, data=OemData(state_vector=vectors)))
    now = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%S")
    header = NdmHeader(creation_date=now, originator=originator, comment=[comment] if comment else [])
    oem = ndmxml2.Oem(header=header, body=OemBody(segment=segments))
    return NdmIo().to_string(oem, NDMFileFormats.KVN)


def export_oem(results_dir: str | Path, out: str | Path | None = None) -> Path:
    """Write the OEM of `results_dir` (default `results_dir/ephemeris.oem`) atomically."""
    results_dir = Path(results_dir)
    if not (results_dir / "ephemeris.parquet").is_file():
        raise ValueError(f"DIR = {str(results_dir)!r}: must be a results directory holding ephemeris.parquet "
                         "(written by `formflight run`)")
    manifest_path = results_dir / "manifest.json"
    epoch_utc = "2010-01-01T00:00:00"
    scenario_name = ""
    if manifest_path.is_file():
        man = read_json(manifest_path)
        epoch_utc = man.get("scenario", {}).get("epoch_utc", epoch_utc)
        scenario_name = man.get("scenario", {}).get("name", "")
    t_s, states = read_ephemerides(results_dir)
    text = oem_text(t_s, states, epoch_utc, comment=f"formflight scenario {scenario_name}".strip())
    out = Path(out) if out is not None else results_dir / "ephemeris.oem"
    return atomic_write_text(out, text, encoding="ascii")
