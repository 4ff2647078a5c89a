"""Argument checks shared by the relative-motion functions: numbers, times, states,
formation names and eccentricities, each error naming its argument."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from formflight._checks import float_array

FORMATIONS = ("ato", "pco")


def _finite(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a finite number") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} = {value!r}: must be a finite number")
    return v


def _times(name: str, t) -> tuple[np.ndarray, bool]:
    arr = np.asarray(t, dtype=float) if not isinstance(t, np.ndarray) else t.astype(float, copy=False)
    scalar = arr.ndim == 0
    return float_array(name, arr.reshape(-1) if scalar else arr, (None,)), scalar


def _states(name: str, x) -> tuple[np.ndarray, bool]:
    arr = np.asarray(x, dtype=float)
    single = arr.ndim == 1
    return float_array(name, arr.reshape(1, -1) if single else arr, (None, 6)), single


def _formation(formation: str) -> str:
    if not isinstance(formation, str) or formation.lower() not in FORMATIONS:
        raise ValueError(f"formation = {formation!r}: must be one of 'ato', 'pco'")
    return formation.lower()


def _eccentricity(e) -> float:
    v = _finite("e", e)
    if not 0.0 <= v < 1.0:
        raise ValueError(f"e = {e!r}: must satisfy 0 <= e < 1 (elliptic chief orbit)")
    return v


def _broadcast_rows(name: str, arr: np.ndarray, n: int) -> np.ndarray:
    if arr.shape[0] == n:
        return arr
    if arr.shape[0] == 1:
        return np.ascontiguousarray(np.broadcast_to(arr, (n,) + arr.shape[1:]))
    raise ValueError(f"{name}: {arr.shape[0]} rows is not allowed; expected 1 or {n}")
