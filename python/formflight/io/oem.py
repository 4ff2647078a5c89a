"""CCSDS Orbit Ephemeris Message (OEM 2.0, KVN) of the ECI ephemerides in a results
directory, written through the ccsds-ndm library: one segment per spacecraft."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from formflight.io.atomic import atomic_write_text
from formflight.io.results import read_ephemerides, read_json
from formflight.timescales import utc_labels


def epoch_string(epoch: str | datetime, t_s: float, time_scale: str = "UTC") -> str:
    """UTC label of epoch + t_s (t_s: SI seconds) as CCSDS ASCII time with nanoseconds (a
    microsecond format would move a LEO state by several millimetres). Leap seconds are
    counted: a state recorded across 23:59:60 is labelled at its true UTC."""
    return utc_labels(epoch, time_scale, [t_s])[0]


def oem_text(t_s: np.ndarray, states: dict[str, np.ndarray], epoch_utc: str, originator: str = "formflight",
             comment: str = "", time_scale: str = "UTC") -> str:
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

    # `epoch_utc` is the scenario epoch, written in `time_scale`; the labels are UTC.
    times = utc_labels(epoch_utc, time_scale, t_s)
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
    epoch, time_scale = "2010-01-01T00:00:00", "UTC"
    scenario_name = ""
    if manifest_path.is_file():
        scen = read_json(manifest_path).get("scenario", {})
        # Manifests written before `epoch` + `time_scale` carry `epoch_utc`.
        epoch = scen.get("epoch", scen.get("epoch_utc", epoch))
        time_scale = scen.get("time_scale", time_scale)
        scenario_name = scen.get("name", "")
    t_s, states = read_ephemerides(results_dir)
    text = oem_text(t_s, states, epoch, comment=f"formflight scenario {scenario_name}".strip(), time_scale=time_scale)
    out = Path(out) if out is not None else results_dir / "ephemeris.oem"
    return atomic_write_text(out, text, encoding="ascii")
