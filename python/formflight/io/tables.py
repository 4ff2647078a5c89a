"""Column tables with unit-suffixed names, written atomically as Parquet or CSV."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np


def write_table(path: str | Path, columns: Mapping[str, np.ndarray], metadata: Mapping[str, str] | None = None) -> Path:
    """Write equal-length columns to `path` (.parquet or .csv) via a temporary file and a
    rename, so a failed write never leaves a half-written file behind."""
    path = Path(path)
    lengths = {k: len(v) for k, v in columns.items()}
    if len(set(lengths.values())) > 1:
        raise ValueError(f"columns: lengths {lengths} differ; every column needs the same length")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        if path.suffix == ".parquet":
            import pyarrow as pa
            import pyarrow.parquet as pq

            table = pa.table({k: np.asarray(v) for k, v in columns.items()})
            if metadata:
                table = table.replace_schema_metadata({**(table.schema.metadata or {}), **{k: str(v) for k, v in metadata.items()}})
            # Float columns of distinct values: dictionaries only cost time (the canx45
            # history wrote in 4.8 s with pyarrow's defaults, 0.8 s so), and zstd over the
            # byte-split floats makes the file a third smaller than snappy (139 -> 91 MB).
            floats = [f.name for f in table.schema if pa.types.is_floating(f.type)]
            pq.write_table(table, tmp, compression="zstd", use_dictionary=[n for n in table.column_names if n not in floats],
                           use_byte_stream_split=floats or False)
        elif path.suffix == ".csv":
            names = list(columns)
            data = np.column_stack([np.asarray(columns[n], dtype=float) for n in names]) if names else np.zeros((0, 0))
            np.savetxt(tmp, data, delimiter=",", header=",".join(names), comments="", fmt="%.17g")
        else:
            raise ValueError(f"path = {str(path)!r}: the file must end in .parquet or .csv")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def read_table(path: str | Path) -> dict[str, np.ndarray]:
    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        t = pq.read_table(path)
        return {n: t.column(n).to_numpy() for n in t.column_names}
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {n: np.asarray(data[n]) for n in data.dtype.names}
