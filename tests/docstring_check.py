"""A small numpy-style docstring checker: which public functions and methods of a package
lack a docstring, or leave a parameter out of its ``Parameters`` section (or name one the
signature does not have), or return a value without a ``Returns`` section."""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import re
import textwrap
from collections.abc import Callable, Iterator
from types import ModuleType

_SECTION = re.compile(r"^(?P<title>[A-Z][A-Za-z ]+)\n-{3,}\s*$", re.MULTILINE)
# "name : type", "name", "x, y : float", "*args", "**kwargs" at the section's indent.
_ENTRY = re.compile(r"^(?P<names>\*{0,2}[A-Za-z_][\w]*(?:\s*,\s*\*{0,2}[A-Za-z_]\w*)*)\s*(?::.*)?$")


def sections(doc: str) -> dict[str, str]:
    """Split a numpy-style docstring into its sections.

    Parameters
    ----------
    doc : str
        The docstring (``inspect.getdoc`` form, dedented).

    Returns
    -------
    dict of str to str
        Section title (``"Parameters"``, ``"Returns"``, ...) to its body; the text before
        the first section is under ``""``.
    """
    out: dict[str, str] = {}
    marks = list(_SECTION.finditer(doc))
    out[""] = doc[: marks[0].start()] if marks else doc
    for k, m in enumerate(marks):
        end = marks[k + 1].start() if k + 1 < len(marks) else len(doc)
        out[m.group("title").strip()] = doc[m.end() : end]
    return out


def documented_names(body: str) -> list[str]:
    """Names a ``Parameters``-like section documents.

    Parameters
    ----------
    body : str
        The section's text below its underline.

    Returns
    -------
    list of str
        Each documented name without its stars, in order.
    """
    body = textwrap.dedent(body.strip("\n"))
    names: list[str] = []
    for line in body.splitlines():
        if not line or line[0].isspace():
            continue
        m = _ENTRY.match(line.rstrip())
        if m:
            names += [n.strip().lstrip("*") for n in m.group("names").split(",")]
    return names


def _returns_value(func: Callable[..., object]) -> bool:
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    except (OSError, TypeError, SyntaxError):
        return False
    top = tree.body[0]
    if not isinstance(top, ast.FunctionDef | ast.AsyncFunctionDef):
        return False
    if top.returns is not None and ast.unparse(top.returns) in ("None", "NoReturn", "Never"):
        return False
    stack: list[ast.AST] = list(top.body)
    while stack:
        node = stack.pop()
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda | ast.ClassDef):
            continue
        if isinstance(node, ast.Return) and node.value is not None:
            if not (isinstance(node.value, ast.Constant) and node.value.value is None):
                return True
        stack.extend(ast.iter_child_nodes(node))
    return False


def _is_cli_parameter(default: object) -> bool:
    try:
        from typer.models import ParameterInfo
    except ImportError:  # pragma: no cover - typer is a dependency
        return False
    return isinstance(default, ParameterInfo)


def problems(func: Callable[..., object], *, skip_first: bool = False) -> list[str]:
    """What a function's docstring misses.

    Parameters
    ----------
    func : callable
        A Python function (plain, or the function under a method/classmethod/staticmethod).
    skip_first : bool
        Leave the first parameter out (``self`` or ``cls`` of a method).

    Returns
    -------
    list of str
        One message per problem; empty when the docstring is complete.
    """
    doc = inspect.getdoc(func)
    if not doc:
        return ["no docstring"]
    secs = sections(doc)
    if not secs[""].strip():
        return ["no summary line before the sections"]
    try:
        params = list(inspect.signature(func).parameters.values())
    except (TypeError, ValueError):
        return []
    if skip_first and params:
        params = params[1:]
    if params and all(_is_cli_parameter(p.default) for p in params):
        # A CLI command: its docstring is the command's --help; each parameter is
        # documented by the help text of its option or argument instead.
        return [f"CLI parameter without help: {p.name}" for p in params if not p.default.help]
    wanted = [p.name for p in params]
    have = documented_names(secs.get("Parameters", "")) + documented_names(
        secs.get("Other Parameters", "")
    )
    out = []
    missing = [n for n in wanted if n not in have]
    if missing:
        out.append("parameters not documented: " + ", ".join(missing))
    extra = [n for n in have if n not in wanted]
    if extra:
        out.append("documented parameters not in the signature: " + ", ".join(extra))
    if _returns_value(func) and not ("Returns" in secs or "Yields" in secs):
        out.append("returns a value but has no Returns section")
    return out


def public_modules(package: ModuleType) -> Iterator[ModuleType]:
    """The package and every submodule with no underscore-led part in its name.

    Parameters
    ----------
    package : module
        An imported package.

    Yields
    ------
    module
        Each public module, imported.
    """
    yield package
    for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue
        yield importlib.import_module(info.name)


def public_names(module: ModuleType) -> list[str]:
    """A module's public names: its ``__all__``, or every name not led by an underscore.

    Parameters
    ----------
    module : module
        An imported module.

    Returns
    -------
    list of str
        The names.
    """
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n in vars(module) if not n.startswith("_")]
    return list(names)


def walk(package: ModuleType) -> Iterator[tuple[str, Callable[..., object], bool]]:
    """Every public function and method defined in the package, once each.

    Parameters
    ----------
    package : module
        An imported package.

    Yields
    ------
    tuple of (str, callable, bool)
        Qualified name, the function, and whether its first parameter is ``self``/``cls``.
    """
    seen: set[int] = set()
    root = package.__name__
    for module in public_modules(package):
        for name in public_names(module):
            obj = getattr(module, name, None)
            home = getattr(obj, "__module__", "") or ""
            if not home.startswith(root) or id(obj) in seen:
                continue
            seen.add(id(obj))
            if inspect.isfunction(obj):
                yield f"{home}.{obj.__qualname__}", obj, False
            elif inspect.isclass(obj):
                yield from _methods(obj, seen)


def _methods(cls: type, seen: set[int]) -> Iterator[tuple[str, Callable[..., object], bool]]:
    for name, raw in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(raw, staticmethod):
            func, bound = raw.__func__, False
        elif isinstance(raw, classmethod):
            func, bound = raw.__func__, True
        elif inspect.isfunction(raw):
            func, bound = raw, True
        else:
            continue
        if id(func) in seen:
            continue
        seen.add(id(func))
        yield f"{cls.__module__}.{cls.__qualname__}.{name}", func, bound
