"""Column tables with unit-suffixed names, written atomically as Parquet or CSV."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from formflight.io.atomic import atomic_path
from formflight.io.schema import arrow_table


def write_table(path: str | Path, columns: Mapping[str, np.ndarray], metadata: Mapping[str, str] | None = None) -> Path:
    """Write equal-length columns to `path` atomically (temporary file, fsync, rename).

    Parameters
    ----------
    path : path
        A ``.parquet`` or ``.csv`` file.
    columns : mapping of str to array (N,)
        Unit- and frame-suffixed column names (``t_s``, ``chief_pos_eci_x_m``, ...).
    metadata : mapping of str to str, optional
        File-level key/values (Parquet only).

    Returns
    -------
    Path
        `path`. A Parquet file gets `t_s` first, epoch columns inside a run (see
        `formflight.io.schema.arrow_table`), bool/int dtypes and per-field units.

    Examples
    --------
    >>> write_table("orbit.parquet", {"t_s": np.arange(3.0), "radius_m": np.full(3, 7e6)})  # doctest: +SKIP
    PosixPath('orbit.parquet')
    """
    path = Path(path)
    lengths = {k: len(v) for k, v in columns.items()}
    if len(set(lengths.values())) > 1:
        raise ValueError(f"columns: lengths {lengths} differ; every column needs the same length")
    with atomic_path(path) as tmp:
        if path.suffix == ".parquet":
            import pyarrow as pa
            import pyarrow.parquet as pq

            table = arrow_table(columns, metadata)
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
    return path


def read_table(path: str | Path) -> dict[str, np.ndarray]:
    """Columns of a ``.parquet`` or ``.csv`` table as numpy arrays, by name.

    Parameters
    ----------
    path : str or pathlib.Path
        The table.

    Returns
    -------
    dict of str to numpy.ndarray
        Column name to values, shape (N,) each.
    """
    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        t = pq.read_table(path)
        return {n: t.column(n).to_numpy() for n in t.column_names}
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {n: np.asarray(data[n]) for n in data.dtype.names or ()}
