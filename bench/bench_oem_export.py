"""OEM export speed and size (docs/performance.md, "OEM export"): formflight's streaming
KVN writer against a yardstick measured in the same run, ccsds-ndm serializing the same
states as KVN through its object model (what the exporter used before).

    python bench/bench_oem_export.py RESULTS_DIR    # e.g. the results of `formflight run canx45`
    python bench/bench_oem_export.py                # runs sk_pco100 for 3 orbits first
"""

from __future__ import annotations

import argparse
import platform
import tempfile
import time
from pathlib import Path

import numpy as np
from formflight.io.oem import export_oem
from formflight.io.results import read_ephemerides


def _ccsds_ndm_kvn(t_s: np.ndarray, states: np.ndarray, name: str) -> str:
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
    from formflight.io.epochs import utc_iso

    times = utc_iso("2010-01-01T00:00:00", t_s)
    km = states / 1000.0
    vectors = [StateVectorAccType(epoch=str(times[i]), x=PositionType(value=float(km[i, 0])),
                                  y=PositionType(value=float(km[i, 1])), z=PositionType(value=float(km[i, 2])),
                                  x_dot=VelocityType(value=float(km[i, 3])), y_dot=VelocityType(value=float(km[i, 4])),
                                  z_dot=VelocityType(value=float(km[i, 5]))) for i in range(len(times))]
    meta = OemMetadata(object_name=name.upper(), object_id=name.upper(), center_name="EARTH", ref_frame="EME2000",
                       time_system="UTC", start_time=str(times[0]), stop_time=str(times[-1]))
    oem = ndmxml2.Oem(header=NdmHeader(creation_date="2026-01-01T00:00:00", originator="bench"),
                      body=OemBody(segment=[OemSegment(metadata=meta, data=OemData(state_vector=vectors))]))
    return NdmIo().to_string(oem, NDMFileFormats.KVN)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("results", nargs="?", help="a results directory (default: run sk_pco100, 3 orbits)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if args.results is None:
            from formflight.runners import run_scenario
            from formflight.scenario import load_scenario

            model = load_scenario("sk_pco100").model_copy(update={"orbits": 3})
            run_scenario(model, Path(tmp) / "run", seed=0)
            results = Path(tmp) / "run"
        else:
            results = Path(args.results)
        t, states = read_ephemerides(results)
        n = sum(len(t) for _ in states)
        t0 = time.perf_counter()
        paths = export_oem(results, Path(tmp) / "oem")
        ours = time.perf_counter() - t0
        size = sum(p.stat().st_size for p in paths)
        name = next(iter(states))
        t0 = time.perf_counter()
        text = _ccsds_ndm_kvn(t, states[name], name)
        yard = (time.perf_counter() - t0) * len(states)  # one spacecraft timed, scaled to all
        print(f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}")
        print(f"states: {n} ({len(states)} spacecraft x {len(t)} samples)")
        print(f"formflight export_oem: {ours:.2f} s, {n / ours:,.0f} states/s, {size / 1e6:.1f} MB in {len(paths)} files")
        print(f"yardstick ccsds-ndm object model -> KVN: {yard:.2f} s, {n / yard:,.0f} states/s, "
              f"{len(text.encode()) * len(states) / 1e6:.1f} MB")


if __name__ == "__main__":
    main()
