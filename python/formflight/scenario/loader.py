"""Load and check scenario files: TOML -> the model of its `kind`, with every problem
reported as one line `path.to.field: value V: allowed: ...`."""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterator
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, Field, TypeAdapter, ValidationError

from formflight.errors import InputError
from formflight.scenario.chief_sources import source_problems
from formflight.scenario.cluster import ClusterScenario
from formflight.scenario.common import Problem, Strict, join
from formflight.scenario.propagation import PropagationScenario
from formflight.scenario.station_keeping import MissionScenario, StationKeepingScenario
from formflight.scenario.suggest import did_you_mean

Scenario = Annotated[PropagationScenario | StationKeepingScenario | MissionScenario | ClusterScenario,
                     Field(discriminator="kind")]
KINDS = ("propagation", "station_keeping", "mission", "cluster")
_ADAPTER: TypeAdapter = TypeAdapter(Scenario)
_MODELS: dict[str, type[BaseModel]] = {"propagation": PropagationScenario, "station_keeping": StationKeepingScenario,
           "mission": MissionScenario, "cluster": ClusterScenario}
BUILTIN_PACKAGE = "formflight.scenarios_builtin"


class ScenarioError(InputError):
    """A scenario with problems; `problems` holds one Problem per line of the message, and
    `.field`, `.value`, `.allowed` are the first one's."""

    def __init__(self, problems: list[Problem], source: str = "") -> None:
        self.problems = problems
        self.source = source
        first = problems[0] if problems else Problem("", None, "")
        super().__init__("\n".join(p.line() for p in problems), first.path, first.value, first.allowed)


def _allowed(err: Any) -> str:
    t, ctx = err["type"], err.get("ctx") or {}
    if t in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        op = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}[t]
        key = {">": "gt", ">=": "ge", "<": "lt", "<=": "le"}[op]
        return f"a number {op} {ctx.get(key)}"
    if t == "finite_number":
        return "a finite number (no NaN or infinity)"
    if t in ("float_type", "float_parsing"):
        return "a number"
    if t in ("int_type", "int_from_float", "int_parsing"):
        return "a whole number"
    if t in ("bool_type", "bool_parsing"):
        return "true or false"
    if t in ("string_type",):
        return "a string"
    if t == "literal_error":
        return f"one of {ctx.get('expected')}"
    if t == "extra_forbidden":
        return "no such key (unknown keys are rejected; see `formflight schema`)"
    if t == "missing":
        return "a value (this key is required)"
    if t in ("union_tag_invalid", "union_tag_not_found"):
        return f"one of {ctx.get('expected_tags', ', '.join(map(repr, KINDS)))} for key `{ctx.get('discriminator', 'kind')}`"
    if t == "string_pattern_mismatch":
        return f"a string matching {ctx.get('pattern')}"
    if t in ("too_short", "too_long"):
        return err["msg"].replace("List should have", "a list with").replace("String should have", "a string with")
    if t in ("list_type", "model_type", "dict_type", "model_attributes_type"):
        return {"list_type": "a list (array of tables)"}.get(t, "a table")
    return err["msg"]


def _loc_path(loc: tuple) -> str:
    # Discriminated unions insert the tag into the location; drop it to keep the file path.
    parts = [str(p) for i, p in enumerate(loc)
             if not (isinstance(p, str) and p in _TAGS and (i == 0 or isinstance(loc[i - 1], int)))]
    return ".".join(parts)


_TAGS = set(KINDS) | {"separation", "formation", "reconfiguration"}


def _walk(model: BaseModel, path: str) -> Iterator[Problem]:
    """Cross-field checks of `model` and of every table below it."""
    if isinstance(model, Strict):
        yield from model.problems(path)
    for name in type(model).model_fields:
        value = getattr(model, name)
        if isinstance(value, BaseModel):
            yield from _walk(value, join(path, name))
        elif isinstance(value, list):
            for i, item in enumerate(value):
                if isinstance(item, BaseModel):
                    yield from _walk(item, join(join(path, name), i))


def dispersion_problems(model: BaseModel) -> Iterator[Problem]:
    """Each dispersed parameter must name a numeric key of the scenario.

    Parameters
    ----------
    model : pydantic.BaseModel
        The scenario.

    Yields
    ------
    Problem
        Each ``montecarlo.dispersions`` entry whose parameter is not a numeric key.
    """
    mc = getattr(model, "montecarlo", None)
    if mc is None:
        return
    data = model.model_dump()
    for i, d in enumerate(mc.dispersions):
        try:
            value = get_path(data, d.parameter)
        except KeyError as exc:
            yield Problem(f"montecarlo.dispersions.{i}.parameter", d.parameter, f"the dotted path of a scenario key ({exc.args[0]})")
            continue
        if value is None and d.apply == "set":
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            yield Problem(f"montecarlo.dispersions.{i}.parameter", d.parameter,
                          f"a numeric key (this one holds {value!r}; set a nominal value first)")


def get_path(data: Any, path: str) -> Any:
    """The value at a dotted key path of nested tables.

    Parameters
    ----------
    data : object
        Nested dicts and lists.
    path : str
        Dotted path; list items by index (``"deputies.0.name"``).

    Returns
    -------
    object
        The value.

    Raises
    ------
    KeyError
        A part of the path that is not there.
    """
    cur = data
    for part in path.split("."):
        if isinstance(cur, dict) and part in cur:
            cur = cur[part]
        elif isinstance(cur, list) and part.isdigit() and int(part) < len(cur):
            cur = cur[int(part)]
        else:
            raise KeyError(f"no key `{part}` in `{path}`")
    return cur


def set_path(data: Any, path: str, value: Any) -> None:
    """Set the value at a dotted key path of nested tables.

    Parameters
    ----------
    data : object
        Nested dicts and lists, changed in place.
    path : str
        Dotted path; list items by index.
    value : object
        The new value.

    Raises
    ------
    KeyError
        A parent that is not there.
    """
    parts = path.split(".")
    cur = get_path(data, ".".join(parts[:-1])) if len(parts) > 1 else data
    last = parts[-1]
    if isinstance(cur, list):
        cur[int(last)] = value
    else:
        cur[last] = value


def _nonfinite(data: Any, path: str = "") -> Iterator[Problem]:
    # TOML allows nan/inf literals; report them by path even where the key itself is wrong.
    if isinstance(data, float) and not math.isfinite(data):
        yield Problem(path, data, "a finite number (no NaN or infinity)")
    elif isinstance(data, dict):
        for k, v in data.items():
            yield from _nonfinite(v, join(path, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _nonfinite(v, join(path, i))


def validate_scenario(data: dict | BaseModel, source: str = ""):
    """The scenario model of a parsed file.

    Parameters
    ----------
    data : dict or pydantic.BaseModel
        The file's tables (or a model, checked again).
    source : str
        Where the data came from, for messages.

    Returns
    -------
    ScenarioBase
        The model of the scenario's kind.

    Raises
    ------
    ScenarioError
        Every problem at once.
    """
    if isinstance(data, BaseModel):
        data = data.model_dump()
    if not isinstance(data, dict):
        raise ScenarioError([Problem("", type(data).__name__, "a table of scenario keys")], source)
    if "kind" not in data:
        raise ScenarioError([Problem("kind", None, f"one of {', '.join(map(repr, KINDS))} (this key is required)")], source)
    try:
        model = _ADAPTER.validate_python(data)
    except ValidationError as exc:
        problems = []
        seen = set()
        for err in exc.errors(include_url=False):
            if err["type"] == "scenario_checks":
                prefix = _loc_path(err["loc"])
                for path, value, allowed in err["ctx"]["problems"]:
                    p = Problem(join(prefix, path) if prefix else path, value, allowed)
                    if p.line() not in seen:
                        seen.add(p.line())
                        problems.append(p)
                continue
            p = Problem(_loc_path(err["loc"]), err.get("input"), _allowed(err))
            if err["type"] in ("union_tag_invalid", "union_tag_not_found"):
                tag = str((err.get("ctx") or {}).get("discriminator", "kind")).strip("'")
                inp = err.get("input")
                p = Problem(join(p.path, tag), inp.get(tag) if isinstance(inp, dict) else inp,
                            f"one of {(err.get('ctx') or {}).get('expected_tags')}")
            if err["type"] == "missing":
                p = Problem(p.path, None, p.allowed)
            if err["type"] == "extra_forbidden":
                p = Problem(p.path, p.value, p.allowed + did_you_mean(_MODELS.get(str(data.get("kind"))), p.path))
            if p.line() not in seen:
                seen.add(p.line())
                problems.append(p)
        raise ScenarioError(problems, source) from None
    return model


def cross_field_problems(model: BaseModel) -> Iterator[Problem]:
    """Checks across keys of a scenario whose keys are each valid on their own.

    Parameters
    ----------
    model : pydantic.BaseModel
        The scenario.

    Yields
    ------
    Problem
        Each rule broken; the run's preconditions only once every cross-key rule holds.
    """
    found = [*_walk(model, ""), *dispersion_problems(model), *source_problems(model)]
    yield from found
    if not found:  # what a run needs of the whole file, once each key makes sense
        from formflight.scenario.preconditions import precondition_problems

        yield from precondition_problems(model)


def builtin_names() -> list[str]:
    """Names of the built-in scenarios.

    Returns
    -------
    list of str
        Sorted names (``formflight list``).
    """
    return sorted(p.name[:-5] for p in resources.files(BUILTIN_PACKAGE).iterdir() if p.name.endswith(".toml"))


def builtin_text(name: str) -> str:
    """The TOML text of a built-in scenario.

    Parameters
    ----------
    name : str
        A built-in name.

    Returns
    -------
    str
        The file's text.
    """
    return resources.files(BUILTIN_PACKAGE).joinpath(f"{name}.toml").read_text(encoding="utf-8")


def read_scenario_text(path_or_name: str | Path) -> tuple[str, str]:
    """The TOML text of a file path or a built-in scenario name.

    Parameters
    ----------
    path_or_name : str or pathlib.Path
        A scenario file, or a built-in name.

    Returns
    -------
    text : str
        The TOML.
    source : str
        Its label: the path, or ``builtin:NAME``.

    Raises
    ------
    ScenarioError
        Neither an existing file nor a built-in name.
    """
    p = Path(path_or_name)
    if p.is_file():
        return p.read_text(encoding="utf-8"), str(p)
    name = str(path_or_name)
    if name in builtin_names():
        return builtin_text(name), f"builtin:{name}"
    if p.suffix == ".toml" or "/" in name:
        raise ScenarioError([Problem("", name, "an existing scenario file")], name)
    raise ScenarioError([Problem("", name, f"a scenario file or a built-in name ({', '.join(builtin_names())})")], name)


def parse_toml(text: str, source: str = "") -> dict:
    """Tables of TOML text.

    Parameters
    ----------
    text : str
        The TOML.
    source : str
        Where it came from, for messages.

    Returns
    -------
    dict
        The tables.

    Raises
    ------
    ScenarioError
        Text that is not valid TOML.
    """
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError([Problem("", source or "<text>", f"valid TOML ({exc})")], source) from None


def load_scenario(path_or_name: str | Path):
    """The scenario model of a TOML file or a built-in scenario.

    Parameters
    ----------
    path_or_name : str or pathlib.Path
        A scenario file, or a built-in name (``formflight list``), e.g. "canx45".

    Returns
    -------
    ScenarioBase
        The model of the scenario's kind (station keeping, mission, cluster, propagation).

    Raises
    ------
    ScenarioError
        Every problem of the file at once, each naming its key, the value and what is allowed.

    Examples
    --------
    >>> import formflight as ff
    >>> ff.load("sk_pco100").kind
    'station_keeping'
    """
    text, source = read_scenario_text(path_or_name)
    data = parse_toml(text, source)
    nonfinite = list(_nonfinite(data))
    if nonfinite:
        try:
            validate_scenario(data, source)
        except ScenarioError as exc:
            paths = {p.path for p in nonfinite}
            raise ScenarioError(nonfinite + [p for p in exc.problems if p.path not in paths], source) from None
    return validate_scenario(data, source)


def loads_scenario(text: str):
    """The scenario model of TOML text.

    Parameters
    ----------
    text : str
        The TOML.

    Returns
    -------
    ScenarioBase
        The model of the scenario's kind.

    Raises
    ------
    ScenarioError
        Every problem at once.
    """
    return validate_scenario(parse_toml(text))


def json_schema() -> dict:
    """The JSON Schema of a scenario file (every kind).

    Returns
    -------
    dict
        Draft 2020-12 schema.
    """
    schema = _ADAPTER.json_schema()
    schema["title"] = "formflight scenario"
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return schema
