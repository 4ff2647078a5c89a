"""The `[montecarlo]` table: which scenario values are dispersed and how.

Each dispersion names a numeric key of the scenario by its dotted path (for example
`deputy.initial.rel_pos_hill_x_m`, `thruster.thrust_n`, `navigation.gps.rel_vel_sigma_m_s`,
`deputies.0.rel_vel_hill_y_m_s`) and a distribution. Random realizations that the simulation
draws itself (GPS noise, outages, thrust errors) follow from the per-run seed, which every run
gets from the campaign's root seed."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Literal

from pydantic import Field

from formflight.scenario.common import Problem, Real, Strict, Whole, join


class Dispersion(Strict):
    """One dispersed value.

    distribution "normal": draw = mean + sigma * N(0, 1); "uniform": draw in [low, high).
    apply "add": value = nominal + draw; "scale": value = nominal * draw; "set": value = draw.
    """

    parameter: str = Field(..., min_length=1, description="Dotted path of the scenario key to disperse.")
    distribution: Literal["normal", "uniform"] = Field("normal", description="normal: mean + sigma N(0,1); uniform: in [low, high).")
    mean: Real = Field(0.0, description="Mean of a normal draw [unit of the key, or - for scale].")
    sigma: Real = Field(0.0, ge=0, description="Standard deviation of a normal draw [unit of the key].")
    low: Real = Field(0.0, description="Lower bound of a uniform draw.")
    high: Real = Field(0.0, description="Upper bound of a uniform draw.")
    apply: Literal["add", "scale", "set"] = Field("add", description="add: nominal + draw; scale: nominal x draw; set: the draw.")

    def problems(self, path: str) -> Iterator[Problem]:
        if self.distribution == "uniform" and not self.high >= self.low:
            yield Problem(join(path, "high"), self.high, f"high >= low ({self.low!r})")


class MonteCarlo(Strict):
    """Campaign settings."""

    root_seed: Whole = Field(20100101, ge=0, le=2**63 - 1, description="Root of every per-run seed.")
    runs: Whole = Field(100, ge=1, le=1_000_000, description="Default number of runs (the CLI --runs overrides).")
    envelope_points: Whole = Field(200, ge=2, le=100_000, description="Samples kept per run for the envelope plots.")
    dispersions: list[Dispersion] = Field(default_factory=list)

    def problems(self, path: str) -> Iterator[Problem]:
        seen: set[str] = set()
        for i, d in enumerate(self.dispersions):
            p = join(join(path, "dispersions"), i)
            if d.parameter in seen:
                yield Problem(join(p, "parameter"), d.parameter, "each parameter dispersed once")
            seen.add(d.parameter)
