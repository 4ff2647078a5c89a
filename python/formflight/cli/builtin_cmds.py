"""`formflight list | show NAME`: the built-in scenarios, to run or to start a file from."""

from __future__ import annotations

import typer


def describe_builtin(text: str) -> str:
    """One-line description of a built-in scenario.

    Parameters
    ----------
    text : str
        The scenario's TOML.

    Returns
    -------
    str
        Its ``description`` key, else the first sentence of its leading comment block.
    """
    import tomllib

    desc = str(tomllib.loads(text).get("description", "")).strip()
    if not desc:
        lead = []
        for line in text.splitlines():
            if not line.startswith("#"):
                break
            lead.append(line.lstrip("#").strip())
        desc = " ".join(x for x in lead if x)
    first = desc.split(". ")[0].split(": ")[0] if len(desc) > 100 else desc
    return first if len(first) <= 110 else first[:107] + "..."


def list_cmd() -> None:
    """List the built-in scenarios, one line each (run one with `formflight run NAME --out DIR`)."""
    import tomllib

    from formflight.scenario.loader import builtin_names, builtin_text

    names = builtin_names()
    width = max(len(n) for n in names)
    for name in names:
        text = builtin_text(name)
        kind = str(tomllib.loads(text).get("kind", "?"))
        typer.echo(f"{name:<{width}}  {kind:<15}  {describe_builtin(text)}")


def show_cmd(name: str = typer.Argument(..., help="A built-in scenario name (see `formflight list`).")) -> None:
    """Print a built-in scenario's TOML, to start a file from: `formflight show canx45 > mine.toml`."""
    from formflight.cli.errors import fail
    from formflight.scenario.loader import builtin_names, builtin_text

    names = builtin_names()
    if name not in names:
        import difflib

        close = difflib.get_close_matches(name, names, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        fail(f"NAME = {name!r}: allowed: a built-in scenario, one of {', '.join(names)}{hint}")
    typer.echo(builtin_text(name), nl=False)


__all__ = ["list_cmd", "show_cmd", "describe_builtin"]
