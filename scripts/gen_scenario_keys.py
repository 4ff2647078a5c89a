"""Print the key tables of docs/scenarios.md from the scenario models (paste them under "## Every key")."""

import typing

from formflight.scenario import (
    ClusterScenario,
    MissionScenario,
    PropagationScenario,
    StationKeepingScenario,
)
from formflight.scenario.station_keeping import (
    FormationPhase,
    ReconfigurationPhase,
    SeparationPhase,
)
from pydantic import BaseModel
from pydantic_core import PydanticUndefined


def sub_model(ann):
    for a in typing.get_args(ann) or (ann,):
        if isinstance(a, type) and issubclass(a, BaseModel):
            return a
        if typing.get_args(a):
            r = sub_model(a)
            if r:
                return r
    return None


def typename(ann):
    s = str(ann).replace("typing.", "").replace("<class '", "").replace("'>", "")
    s = s.replace("Annotated[int, BeforeValidator(func=<function _whole at", "int").split(" at 0x")[
        0
    ]
    if s.startswith("list[Annotated["):
        return "table array (the mission phases below)"
    if "Literal" in s:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(ann))
    if "_whole" in s or s.startswith("Annotated[int"):
        return "whole number"
    return {
        "float": "number",
        "int": "whole number",
        "bool": "true/false",
        "str": "string",
        "float | None": "number (optional)",
        "str | None": "string (optional)",
    }.get(s, s)


def unit(name):
    for suf, u in [
        ("_m_s2", "m/s^2"),
        ("_m_s", "m/s"),
        ("_kg_m2", "kg/m^2"),
        ("_kg", "kg"),
        ("_n", "N"),
        ("_deg_s", "deg/s"),
        ("_deg", "deg"),
        ("_s", "s"),
        ("_m", "m"),
        ("_frac", "fraction"),
        ("_utc", "UTC"),
    ]:
        if name.endswith(suf):
            return u
    return "-"


def rows(model, prefix, out, seen):
    for name, f in model.model_fields.items():
        path = f"{prefix}{name}"
        sm = sub_model(f.annotation)
        if name == "montecarlo":
            out.append(
                (
                    path,
                    "table",
                    "-",
                    "none",
                    "Campaign settings, see [the montecarlo table](#the-montecarlo-table).",
                )
            )
            continue
        if sm is not None and name not in ("phases",):
            islist = typing.get_origin(f.annotation) is list
            out.append(
                (
                    path + ("[]" if islist else ""),
                    "table" + (" array" if islist else ""),
                    "-",
                    "",
                    (f.description or sm.__doc__ or "").split("\n")[0],
                )
            )
            if (sm, path) not in seen:
                seen.add((sm, path))
                rows(sm, path + ("[]." if islist else "."), out, seen)
            continue
        d = f.default
        if f.default_factory is not None:
            made = f.default_factory()  # type: ignore[call-arg]
            if isinstance(made, BaseModel):
                dv = "(table)"
            elif isinstance(made, list) and made and isinstance(made[0], BaseModel):
                dv = "(the CanX-4&5 phases)" if path == "phases" else "(tables)"
            else:
                dv = repr(made)
        elif d is PydanticUndefined:
            dv = "required"
        else:
            dv = "none" if d is None else repr(d)
        out.append(
            (
                path,
                typename(f.annotation),
                unit(name),
                dv,
                # `][` would read as a Markdown reference link ("[.fff][Z]").
                (f.description or "").replace("|", "\\|").replace("][", "]\\["),
            )
        )


def table(model, prefix=""):
    out = []
    rows(model, prefix, out, set())
    lines = ["| key | type | unit | default | meaning |", "|---|---|---|---|---|"]
    for p, t, u, dv, desc in out:
        lines.append(f"| `{p}` | {t} | {u} | {dv} | {desc} |")
    return "\n".join(lines)


for title, m in [
    ("propagation", PropagationScenario),
    ("station_keeping", StationKeepingScenario),
    ("mission", MissionScenario),
    ("mission phase: separation", SeparationPhase),
    ("mission phase: formation", FormationPhase),
    ("mission phase: reconfiguration", ReconfigurationPhase),
    ("cluster", ClusterScenario),
]:
    print(f"\n### {title}\n")
    print(table(m, "phases[]." if "phase" in title else ""))

print("\n### The montecarlo table\n")
print("Any kind may carry it; see [montecarlo.md](montecarlo.md).\n")
from formflight.scenario.montecarlo_table import MonteCarlo  # noqa: E402

print(table(MonteCarlo, "montecarlo."))
