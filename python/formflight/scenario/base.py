"""Keys every scenario file has, whatever its kind."""

from __future__ import annotations

from pydantic import Field
from typing import Literal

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
