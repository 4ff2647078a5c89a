"""Keys every scenario file has, whatever its kind."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator
from pydantic_core import PydanticCustomError

from formflight.scenario.common import SCHEMA_VERSION, Strict
from formflight.scenario.epoch import (
    DEFAULT_EPOCH,
    TimeScale,
    epoch_before,
    epoch_problems,
    legacy_epoch_utc,
)
from formflight.scenario.montecarlo_table import MonteCarlo


class ScenarioBase(Strict):
    """Keys every scenario file has."""

    schema_version: Literal[1] = Field(SCHEMA_VERSION, description="Scenario file format version.")
    name: str = Field("", max_length=200, description="Free-text name of the scenario.")
    description: str = Field("", max_length=4000, description="Free text.")
    epoch: str = Field(DEFAULT_EPOCH, description="Start epoch: a TOML datetime or ISO 8601 text "
                       "YYYY-MM-DDThh:mm:ss[.fffffffff], in `time_scale` (23:59:60 allowed at UTC leap seconds).")
    time_scale: TimeScale = Field("UTC", description="Time scale `epoch` is written in.")
    eop_file: str | None = Field(None, description="IERS finals2000A file of Earth orientation parameters; "
                                 "none: zero polar motion and dX, dY, UT1 = UTC.")
    montecarlo: MonteCarlo | None = Field(None, description="Campaign settings for `formflight mc`.")

    _epoch_text = field_validator("epoch", mode="before")(epoch_before)
    _legacy_epoch = model_validator(mode="before")(legacy_epoch_utc)

    @model_validator(mode="after")
    def _epoch_checks(self):
        problems = list(epoch_problems(self.epoch, self.time_scale, self.eop_file))
        if problems:
            raise PydanticCustomError("scenario_checks", "{summary}", {
                "summary": "; ".join(p.line() for p in problems),
                "problems": [(p.path, p.value, p.allowed) for p in problems]})
        return self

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
