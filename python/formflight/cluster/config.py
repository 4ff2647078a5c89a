"""Cluster-navigation configuration (SI units) and its validation.

`ClusterConfig` is what the Rust core runs; `formflight.cluster.scenario.cluster_config`
builds it from a scenario file's `ClusterScenario` (formflight.scenario).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from formflight.gravity import Gravity

_MU_EGM2008 = Gravity.point_mass().mu


class FailureSpec(BaseModel):
    """A chaser that stops maneuvering at `t_s`, after one last impulse `dv_hill_m_s`
    (its own Hill frame: radial, along-track, normal) [m/s]."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    satellite: int = Field(ge=0)
    t_s: float = Field(ge=0.0, allow_inf_nan=False)
    dv_hill_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)


class ClusterConfig(BaseModel):
    """Everything a cluster run needs, in SI units.

    initial_states_eci: (N, 6) ECI states [m, m/s]; lead: index of the lead (never
    maneuvers); dimensions: 2 (co-planar guidance) or 3. The field: spacing_m (designed
    spacing d), keep_out_m (r_ko < d/2), ridge_length_m (default (d - r_ko)/2);
    continuation_ratio (working spacing max(d, anchor distance / ratio); 0 = off),
    continuation_anchor ("lead": distance to the lead; "farthest": to the farthest
    trusted satellite);
    max_step_m (cap on the intermediate target). Targeting: transfer_time_s (t_f),
    max_approach_speed_m_s (v_max: t_f = step / v_max between t_f and half an orbit;
    None = t_f fixed),
    guidance_period_s (re-planning), target_velocity ("comoving", the paper's eq. 4
    "circular", or "natural": circular far out, comoving once formed). Truth: duration_s, truth_step_s (RK4; divides the guidance period),
    gravity_degree (1 two-body ... 6 J2..J6). Sensors: gps_pos_sigma_m,
    gps_vel_sigma_m_s, rel_pos_sigma_m, sensing_range_m (None = unlimited). seed;
    failure (FailureSpec or None); guard_bound_m (ignore a satellite that left this
    distance from the lead after reaching it; None = no guard).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, arbitrary_types_allowed=True)

    initial_states_eci: np.ndarray
    names: tuple[str, ...] | None = None
    lead: int = Field(0, ge=0)
    dimensions: Literal[2, 3] = 2
    spacing_m: float = Field(1000.0, gt=0.0, allow_inf_nan=False)
    keep_out_m: float = Field(200.0, gt=0.0, allow_inf_nan=False)
    ridge_length_m: float | None = Field(None, gt=0.0, allow_inf_nan=False)
    continuation_ratio: float = Field(1.3, ge=0.0, allow_inf_nan=False)
    continuation_anchor: Literal["lead", "farthest"] = "lead"
    max_step_m: float = Field(100_000.0, gt=0.0, allow_inf_nan=False)
    transfer_time_s: float = Field(200.0, gt=0.0, allow_inf_nan=False)
    max_approach_speed_m_s: float | None = Field(None, gt=0.0, allow_inf_nan=False)
    guidance_period_s: float = Field(30.0, gt=0.0, allow_inf_nan=False)
    duration_s: float = Field(10_000.0, gt=0.0, allow_inf_nan=False)
    truth_step_s: float = Field(1.0, gt=0.0, allow_inf_nan=False)
    target_velocity: Literal["comoving", "circular", "natural"] = "comoving"
    gravity_degree: int = Field(1, ge=1, le=6)
    gps_pos_sigma_m: float = Field(5.0, ge=0.0, allow_inf_nan=False)
    gps_vel_sigma_m_s: float = Field(0.05, ge=0.0, allow_inf_nan=False)
    rel_pos_sigma_m: float = Field(1.0, ge=0.0, allow_inf_nan=False)
    sensing_range_m: float | None = Field(None, gt=0.0, allow_inf_nan=False)
    seed: int = Field(0, ge=0, lt=2**64)
    failure: FailureSpec | None = None
    guard_bound_m: float | None = Field(None, gt=0.0, allow_inf_nan=False)

    @field_validator("initial_states_eci", mode="before")
    @classmethod
    def _states(cls, v):
        from formflight._checks import float_array

        arr = float_array("initial_states_eci", v, (None, 6))
        if arr.shape[0] < 2:
            raise ValueError(f"initial_states_eci: {arr.shape[0]} satellites is not allowed; need at least 2")
        return arr

    @model_validator(mode="after")
    def _consistent(self):
        n = self.initial_states_eci.shape[0]
        if self.lead >= n:
            raise ValueError(f"lead = {self.lead}: must be a satellite index 0..{n - 1}")
        if self.names is not None and len(self.names) != n:
            raise ValueError(f"names: {len(self.names)} names for {n} satellites")
        if self.keep_out_m >= 0.5 * self.spacing_m:
            raise ValueError(f"keep_out_m = {self.keep_out_m}: must be less than half of spacing_m = {self.spacing_m}")
        if 0.0 < self.continuation_ratio < 1.0:
            raise ValueError(f"continuation_ratio = {self.continuation_ratio}: must be 0 (off) or >= 1")
        ratio = self.guidance_period_s / self.truth_step_s
        if abs(ratio - round(ratio)) > 1e-9 * max(ratio, 1.0) or round(ratio) < 1:
            raise ValueError(f"truth_step_s = {self.truth_step_s}: must divide guidance_period_s = "
                             f"{self.guidance_period_s} a whole number of times")
        if self.failure is not None and (self.failure.satellite >= n or self.failure.satellite == self.lead):
            raise ValueError(f"failure.satellite = {self.failure.satellite}: must be a chaser index 0..{n - 1} "
                             f"other than the lead {self.lead}")
        r = np.linalg.norm(self.initial_states_eci[:, :3], axis=1)
        low = np.flatnonzero(r <= Gravity.point_mass().radius)
        if low.size:
            raise ValueError(f"initial_states_eci[{low[0]}]: |r| = {r[low[0]]} m is below the Earth's radius")
        return self

    @property
    def n_satellites(self) -> int:
        return int(self.initial_states_eci.shape[0])

    @property
    def gravity(self) -> Gravity:
        return Gravity.egm2008(self.gravity_degree)

    def satellite_names(self) -> tuple[str, ...]:
        if self.names is not None:
            return self.names
        return tuple("lead" if i == self.lead else f"chaser{i}" for i in range(self.n_satellites))


def circular_state(position_m, normal=(0.0, 0.0, 1.0), mu: float = _MU_EGM2008) -> np.ndarray:
    """ECI state of a circular orbit through `position_m` [m], velocity along normal x r."""
    r = np.asarray(position_m, dtype=float)
    d = np.cross(np.asarray(normal, dtype=float), r)
    if np.linalg.norm(d) < 1e-12 * np.linalg.norm(r):
        raise ValueError(f"position_m = {r.tolist()}: must not be parallel to the orbit normal {list(normal)}")
    v = math.sqrt(mu / np.linalg.norm(r)) * d / np.linalg.norm(d)
    return np.concatenate([r, v])
