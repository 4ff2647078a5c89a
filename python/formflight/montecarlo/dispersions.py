"""Per-run seeds from one root seed, and the dispersed scenario of each run.

Run i of a campaign with root seed R uses SeedSequence(R, spawn_key=(i,)); its first child
draws the dispersions, its second gives the seed handed to the simulation (GPS noise,
outages, thrust errors). A run's numbers therefore depend only on (R, i), not on the number
of runs, their order, or the machine that computes them."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from formflight.scenario import MonteCarlo, get_path, set_path, validate_scenario


def run_seeds(root_seed: int, index: int) -> tuple[np.random.Generator, int]:
    """Generator for the dispersions and simulation seed of one run.

    Parameters
    ----------
    root_seed : int
        The campaign's root seed.
    index : int
        Run index, >= 0.

    Returns
    -------
    rng : numpy.random.Generator
        Draws the run's dispersions.
    seed : int
        The run's simulation seed.

    Raises
    ------
    ValueError
        A negative index.
    """
    if index < 0:
        raise ValueError(f"index = {index}: must be >= 0")
    ss = np.random.SeedSequence(int(root_seed), spawn_key=(int(index),))
    disp_ss, sim_ss = ss.spawn(2)
    sim_seed = int(sim_ss.generate_state(1, dtype=np.uint64)[0])
    return np.random.Generator(np.random.PCG64(disp_ss)), sim_seed


def draw(mc: MonteCarlo, rng: np.random.Generator, nominal: dict) -> dict[str, float]:
    """The dispersed values of one run.

    Parameters
    ----------
    mc : MonteCarlo
        The ``[montecarlo]`` table.
    rng : numpy.random.Generator
        The run's dispersion generator (`run_seeds`).
    nominal : dict
        The nominal scenario, for relative dispersions.

    Returns
    -------
    dict of str to float
        {parameter: value}, in the order of the table.
    """
    values: dict[str, float] = {}
    for d in mc.dispersions:
        if d.distribution == "normal":
            x = d.mean + d.sigma * float(rng.standard_normal())
        else:
            x = d.low + (d.high - d.low) * float(rng.random())
        if d.apply == "set":
            v = x
        else:
            base = get_path(nominal, d.parameter)
            v = base + x if d.apply == "add" else base * x
        values[d.parameter] = float(v)
    return values


def apply_values(nominal: dict, values: dict[str, float]) -> tuple[dict, dict[str, float]]:
    """A scenario table with dispersed values put in place.

    Whole-number keys (counts) take the rounded draw, which is what the run records.

    Parameters
    ----------
    nominal : dict
        The nominal scenario.
    values : dict of str to float
        {dotted key: value}.

    Returns
    -------
    table : dict
        The dispersed scenario.
    used : dict of str to float
        The values as used.
    """
    data = copy.deepcopy(nominal)
    used: dict[str, float] = {}
    for path, v in values.items():
        current = get_path(data, path)
        if isinstance(current, int) and not isinstance(current, bool):
            v = int(round(v))
        set_path(data, path, v)
        used[path] = float(v)
    return data, used


def dispersed_scenario(nominal: dict, values: dict[str, float]):
    """The checked scenario model with dispersed values put in place.

    Parameters
    ----------
    nominal : dict
        The nominal scenario.
    values : dict of str to float
        {dotted key: value}.

    Returns
    -------
    ScenarioBase
        The dispersed scenario.

    Raises
    ------
    ScenarioError
        A draw outside the allowed range (the run then fails with that message).
    """
    return validate_scenario(apply_values(nominal, values)[0])


def nominal_dict(scenario: Any) -> dict:
    """A scenario model as a JSON-able dict (what campaigns ship to workers).

    Parameters
    ----------
    scenario : ScenarioBase
        The scenario.

    Returns
    -------
    dict
        Its dump.
    """
    return scenario.model_dump(mode="json")
