""""Did you mean" for unknown keys: the known keys of the table an unknown key sits in."""

from __future__ import annotations

import difflib
import types
import typing
from typing import Any

from pydantic import BaseModel

# Keys an earlier schema had, with what says the same now.
REPLACED_KEYS = {"tie_to_slews": 'replaced by `outage_model = "slews"`'}


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """Every pydantic model a field annotation can hold (through Optional, lists, unions)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    origin = typing.get_origin(annotation)
    if origin is not None or isinstance(annotation, types.UnionType):
        for arg in typing.get_args(annotation):
            out.extend(_models_in(arg))
    return out


def known_keys(root: type[BaseModel], path: list[str]) -> set[str]:
    """Keys allowed in a table of a scenario model.

    Parameters
    ----------
    root : type of pydantic.BaseModel
        The scenario model.
    path : list of str
        Dotted path of the table, split (list indices are skipped).

    Returns
    -------
    set of str
        The table's keys.
    """
    models = [root]
    for part in path:
        if part.isdigit():
            continue
        nxt: list[type[BaseModel]] = []
        for m in models:
            field = m.model_fields.get(part)
            if field is not None:
                nxt.extend(_models_in(field.annotation))
        models = nxt
    return {k for m in models for k in m.model_fields}


def did_you_mean(root: type[BaseModel] | None, dotted: str) -> str:
    """A suggestion for an unknown key.

    Parameters
    ----------
    root : type of pydantic.BaseModel or None
        The scenario model the key was read into.
    dotted : str
        Dotted path of the unknown key.

    Returns
    -------
    str
        `` (did you mean `x`?)`` for the closest known key, or "" if none is close.
    """
    if root is None or not dotted:
        return ""
    parts = dotted.split(".")
    if parts[-1] in REPLACED_KEYS:
        return f" ({REPLACED_KEYS[parts[-1]]})"
    close = difflib.get_close_matches(parts[-1], sorted(known_keys(root, parts[:-1])), n=1, cutoff=0.6)
    return f" (did you mean `{close[0]}`?)" if close else ""
