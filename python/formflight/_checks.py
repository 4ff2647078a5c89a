"""Argument checks shared by the Python API: each error names the argument."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def finite_positive(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number > 0") from None
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")
    return v


def finite_non_negative(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number >= 0") from None
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name} = {value!r}: must be a finite number >= 0")
    return v


def float_array(name: str, value: Any, shape: tuple[int | None, ...]) -> np.ndarray:
    """Contiguous float64 copy of `value` with the given shape (None = any length)."""
    try:
        arr = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: cannot be read as an array of numbers") from None
    if arr.ndim != len(shape) or any(s is not None and a != s for a, s in zip(arr.shape, shape)):
        want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
        raise ValueError(f"{name}: shape {arr.shape} is not allowed; expected {want}")
    if not np.all(np.isfinite(arr)):
        idx = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        raise ValueError(f"{name}{list(idx)} = {arr[idx]}: must be finite (no NaN or infinity)")
    return arr
