"""Argument checks shared by the Python API: each error names the argument."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from formflight.errors import InputError


def bad(name: str, value: Any, allowed: str, shown: str | None = None) -> InputError:
    """The InputError of argument `name` holding `value`, with what is allowed."""
    if shown == "":
        message = f"{name}: {allowed}"
    else:
        message = f"{name} = {repr(value) if shown is None else shown}: {allowed}"
    return InputError(message, name, value, allowed)


def finite_positive(name: str, value: Any) -> float:
    """A finite number > 0, or an error naming it.

    Parameters
    ----------
    name : str
        The argument's name, used in errors.
    value : object
        The value to read as a float.

    Returns
    -------
    float
        The value.

    Raises
    ------
    InputError
        Not a number, not finite, or <= 0.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise bad(name, value, "must be a number > 0") from None
    if not math.isfinite(v) or v <= 0.0:
        raise bad(name, value, "must be a finite number > 0")
    return v


def finite_non_negative(name: str, value: Any) -> float:
    """A finite number >= 0, or an error naming it.

    Parameters
    ----------
    name : str
        The argument's name, used in errors.
    value : object
        The value to read as a float.

    Returns
    -------
    float
        The value.

    Raises
    ------
    InputError
        Not a number, not finite, or < 0.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise bad(name, value, "must be a number >= 0") from None
    if not math.isfinite(v) or v < 0.0:
        raise bad(name, value, "must be a finite number >= 0")
    return v


def float_array(name: str, value: Any, shape: tuple[int | None, ...]) -> np.ndarray:
    """A contiguous float64 copy of `value` with the given shape.

    Parameters
    ----------
    name : str
        The argument's name, used in errors.
    value : array_like
        The value to read.
    shape : tuple of (int or None)
        Expected shape; None stands for any length.

    Returns
    -------
    numpy.ndarray
        The array, all finite.

    Raises
    ------
    InputError
        Not numbers, the wrong shape, or a NaN or infinity (naming its index).
    """
    try:
        arr = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise bad(name, value, "cannot be read as an array of numbers", shown="") from None
    want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
    if arr.ndim != len(shape) or any(s is not None and a != s for a, s in zip(arr.shape, shape)):
        raise bad(name, arr.shape, f"shape {arr.shape} is not allowed; expected {want}", shown="")
    if not np.all(np.isfinite(arr)):
        idx = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        raise bad(f"{name}{list(idx)}", float(arr[idx]), "must be finite (no NaN or infinity)", shown=str(arr[idx]))
    return arr
