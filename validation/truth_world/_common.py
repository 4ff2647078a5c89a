"""Shared pieces of the truth-world studies: the scenarios they fly and the record columns."""

from __future__ import annotations

import formflight as ff
import numpy as np
from formflight.scenario.truth import Truth

CHIEF_POS = [f"chief_pos_eci_{c}_m" for c in "xyz"]
CHIEF_VEL = [f"chief_vel_eci_{c}_m_s" for c in "xyz"]
DEPUTY_POS = [f"deputy_pos_eci_{c}_m" for c in "xyz"]
DEPUTY_VEL = [f"deputy_vel_eci_{c}_m_s" for c in "xyz"]


def scenario(name: str = "sk_ato1000", *, full_truth: bool, orbits: int = 10, mode: str = "hybrid",
             accel_psd: float | None = None, correlation: float | None = None, truth: Truth | None = None, **gps):
    """`name` with the EKF navigation the paper flies (hybrid control state, eq. 27) and either the
    default full truth (`Truth()`, or `truth` when given) or the onboard J2..J6 as truth; `accel_psd` sets both
    spacecraft's white-acceleration density [m/s^2/sqrt(Hz)], `correlation` their correlation
    (navigation.ekf.accel_noise_correlation); `gps` overrides [navigation.gps]."""
    m = ff.load(name)
    nav = m.navigation
    ekf = nav.ekf if accel_psd is None else nav.ekf.model_copy(update={
        "chief_accel_noise_m_s2_per_sqrt_hz": accel_psd, "deputy_accel_noise_m_s2_per_sqrt_hz": accel_psd})
    if correlation is not None:
        ekf = ekf.model_copy(update={"accel_noise_correlation": correlation})
    nav = nav.model_copy(update={"mode": mode, "ekf": ekf, "gps": nav.gps.model_copy(update=gps)})
    return m.model_copy(update={"truth": (truth or Truth()) if full_truth else None, "navigation": nav, "orbits": orbits})


def columns(h: dict, names: list[str]) -> np.ndarray:
    return np.column_stack([h[c] for c in names])
