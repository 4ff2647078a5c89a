""""Did you mean" for unknown keys: the known keys of the table an unknown key sits in."""

from __future__ import annotations

import difflib
import types
import typing
from typing import Any

from pydantic import BaseModel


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
    """Keys allowed in the table at dotted `path` below the model `root`."""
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
    """' (did you mean `x`?)' for the unknown key at `dotted`, or '' if nothing is close."""
    if root is None or not dotted:
        return ""
    parts = dotted.split(".")
    close = difflib.get_close_matches(parts[-1], sorted(known_keys(root, parts[:-1])), n=1, cutoff=0.6)
    return f" (did you mean `{close[0]}`?)" if close else ""
