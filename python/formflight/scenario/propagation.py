"""Free flight of a chief and any number of deputies under the truth force model."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Literal

from pydantic import Field

from formflight.scenario.base import ScenarioBase
from formflight.scenario.chief_sources import Chief, default_chief
from formflight.scenario.common import (
    Dynamics,
    Problem,
    Real,
    RelativeState,
    Whole,
    join,
)


class DeputyStart(RelativeState):
    """A deputy given by its initial state relative to the chief (Hill frame)."""

    name: str = Field("deputy", pattern=r"^[A-Za-z][A-Za-z0-9_]{0,31}$", description="Spacecraft name (column prefix).")


class PropagationScenario(ScenarioBase):
    """Propagate the chief (and deputies) for a whole number of chief orbits."""

    kind: Literal["propagation"] = Field("propagation", description="Scenario kind (selects the model and the runner).")
    chief: Chief = Field(default_factory=default_chief)
    dynamics: Dynamics = Field(default_factory=Dynamics)
    deputies: list[DeputyStart] = Field(default_factory=list, max_length=100)
    orbits: Whole = Field(1, ge=1, le=10_000, description="Chief orbital periods to propagate [-].")
    integrator: Literal["rk4", "dop853"] = Field("rk4", description="Fixed-step RK4 (dynamics.step_s) or adaptive DOP853.")
    rtol: Real = Field(1e-12, gt=0, le=1e-3, description="DOP853 relative tolerance [-].")
    output_step_s: Real = Field(10.0, gt=0, description="Interval between recorded states [s].")

    def problems(self, path: str) -> Iterator[Problem]:
        names = ["chief"]
        for i, d in enumerate(self.deputies):
            if d.name in names:
                yield Problem(join(join("deputies", i), "name"), d.name, "a name not used by another spacecraft")
            names.append(d.name)
            r = (d.rel_pos_hill_x_m ** 2 + d.rel_pos_hill_y_m ** 2 + d.rel_pos_hill_z_m ** 2) ** 0.5
            if r > 1000e3:
                yield Problem(join(join("deputies", i), "rel_pos_hill_x_m"), d.rel_pos_hill_x_m,
                              f"a relative distance <= 1000 km (this deputy is {r:.0f} m away)")
        if self.integrator == "rk4":
            ratio = self.output_step_s / self.dynamics.step_s
            if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
                yield Problem("output_step_s", self.output_step_s,
                              f"a whole multiple of dynamics.step_s ({self.dynamics.step_s:g} s) with rk4")
