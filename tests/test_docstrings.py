"""Every public function and method of formflight carries a numpy-style docstring that
documents each of its parameters (and its return value), and the docstrings' examples run."""

from __future__ import annotations

import doctest
import inspect

import formflight
import pytest
import typer
from docstring_check import documented_names, problems, sections, walk

# Modules left out of the check. Empty since issue #17 (item 6) documented fiona, mission,
# maneuvers, runners and scenario.station_keeping; a module may be listed here only while it
# is being rewritten elsewhere, with the issue that brings its docstrings.
EXEMPT_UNTIL_CONFIG_SPINE_MERGE: tuple[str, ...] = ()


def _exempt(qualname: str) -> bool:
    return any(qualname == m or qualname.startswith(m + ".") for m in EXEMPT_UNTIL_CONFIG_SPINE_MERGE)


API = [(q, f, b) for q, f, b in walk(formflight) if not _exempt(q)]


def test_the_walk_finds_the_public_api():
    names = {q for q, _, _ in API}
    # Functions of a subpackage and a module, methods and classmethods are all seen.
    assert "formflight.scenario.loader.load_scenario" in names
    assert "formflight.relative.hcw_stm" in names
    assert "formflight.gravity.Gravity.egm2008" in names
    assert "formflight.cluster.simulate.ClusterResults.time_to_converge" in names
    assert any(q.startswith("formflight.io.") for q in names)
    assert len(API) > 100


@pytest.mark.parametrize("qualname, func, bound", API, ids=[q for q, _, _ in API])
def test_public_function_has_a_numpy_docstring(qualname, func, bound):
    assert problems(func, skip_first=bound) == []


def test_the_checker_catches_what_it_should():
    def undocumented(a, b):
        return a + b

    def partial(a, b):
        """Add.

        Parameters
        ----------
        a : float
            One [m].

        Returns
        -------
        float
            The sum [m].
        """
        return a + b

    def complete(a, *, b=1.0, **extra):
        """Add.

        Parameters
        ----------
        a, b : float
            Addends [m].
        **extra
            Ignored.
        """
        print(a + b)

    def cli_command(out: str = typer.Option(..., "--out", help="Results directory."),
                    seed: int = typer.Option(0, "--seed")) -> None:
        """Run something."""

    assert problems(undocumented) == ["no docstring"]
    assert problems(cli_command) == ["CLI parameter without help: seed"]
    assert problems(partial) == ["parameters not documented: b"]
    assert problems(complete) == []
    assert documented_names(sections(inspect.getdoc(complete) or "")["Parameters"]) == ["a", "b", "extra"]


@pytest.mark.parametrize("module", sorted({f.__module__ for _, f, _ in API}))
def test_docstring_examples_run(module):
    import importlib

    mod = importlib.import_module(module)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(mod):
        runner.run(test)
    assert runner.failures == 0
