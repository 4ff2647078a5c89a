"""Keys every scenario file has, whatever its kind."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from formflight.scenario.common import SCHEMA_VERSION, Strict
from formflight.scenario.montecarlo_table import MonteCarlo


class ScenarioBase(Strict):
    """Keys every scenario file has."""

    schema_version: Literal[1] = Field(SCHEMA_VERSION, description="Scenario file format version.")
    name: str = Field("", max_length=200, description="Free-text name of the scenario.")
    description: str = Field("", max_length=4000, description="Free text.")
    epoch_utc: str = Field("2010-01-01T00:00:00", pattern=r"^\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}(\.\d+)?Z?$",
                           description="Start epoch, ISO 8601 UTC (YYYY-MM-DDThh:mm:ss[.fff][Z]).")
    montecarlo: MonteCarlo | None = Field(None, description="Campaign settings for `formflight mc`.")

    @model_validator(mode="after")
    def _cross_field_checks(self):
        # Checks across keys run here so that constructing a model in Python is guarded
        # like loading a file; `validate_scenario` turns the error back into one line per
        # problem with its own path.
        from formflight.scenario.loader import cross_field_problems

        problems = list(cross_field_problems(self))
        if problems:
            raise PydanticCustomError("scenario_checks", "{summary}", {
                "summary": "; ".join(p.line() for p in problems),
                "problems": [(p.path, p.value, p.allowed) for p in problems]})
        return self
