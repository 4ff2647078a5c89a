"""A small TOML writer for tests (scenario dumps and generated tables)."""

from __future__ import annotations

import json


def to_toml(data: dict, prefix: str = "") -> str:
    """Enough TOML for a scenario dump: scalars, tables, arrays of tables (None left out)."""
    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v, ensure_ascii=False)
        if isinstance(v, float):
            return repr(v)
        return str(v)

    lines, tables, arrays = [], [], []
    for k, v in data.items():
        if v is None:
            continue
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            arrays.append((k, v))
        elif isinstance(v, list):
            lines.append(f"{k} = [{', '.join(val(x) for x in v)}]")
        else:
            lines.append(f"{k} = {val(v)}")
    text = "\n".join(lines) + "\n"
    for k, v in tables:
        name = f"{prefix}{k}"
        text += f"\n[{name}]\n" + to_toml(v, name + ".")
    for k, items in arrays:
        name = f"{prefix}{k}"
        for item in items:
            text += f"\n[[{name}]]\n" + to_toml(item, name + ".")
    return text
