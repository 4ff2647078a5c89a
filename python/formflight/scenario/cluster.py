"""A co-planar (2D) or 3D cluster navigating by potential fields and CW targeting
(Kimmich 2009). Positions are ECI; the paper's km become metres here."""

from __future__ import annotations

import math
from typing import Iterator, Literal

from pydantic import Field

from formflight.scenario.base import ScenarioBase
from formflight.scenario.common import (EARTH_RADIUS_M, MAX_APOGEE_ALTITUDE_M, MIN_PERIGEE_ALTITUDE_M,
                                        Dynamics, Problem, Real, Strict, Whole, join)


class ClusterDynamics(Dynamics):
    """Truth dynamics of the cluster: two-body by default, as in the paper."""

    gravity_degree: Whole = Field(1, ge=1, le=6, description="Zonal degree: 1 point mass (paper), up to 6 (J2..J6) [-].")


class Satellite(Strict):
    """One cluster member; velocity defaults to the circular velocity at its position."""

    name: str = Field(..., pattern=r"^[A-Za-z][A-Za-z0-9_]{0,31}$", description="Satellite name (column prefix).")
    role: Literal["lead", "chaser"] = Field("chaser", description="lead: flies its circular orbit; chaser: navigates.")
    pos_x_m: Real = Field(..., description="ECI x [m].")
    pos_y_m: Real = Field(..., description="ECI y [m].")
    pos_z_m: Real = Field(0.0, description="ECI z [m].")
    vel_x_m_s: Real | None = Field(None, description="ECI velocity x [m/s]; all three or none (circular).")
    vel_y_m_s: Real | None = Field(None, description="ECI velocity y [m/s].")
    vel_z_m_s: Real | None = Field(None, description="ECI velocity z [m/s].")
    stops_navigating_at_s: Real | None = Field(None, ge=0, description="Failure: stop maneuvering at this time [s].")


class RandomCluster(Strict):
    """Satellites placed at random (seeded by the run seed) around the lead."""

    count: Whole = Field(..., ge=2, le=1000, description="Satellites including the lead [-].")
    radius_m: Real = Field(50e3, gt=0, le=1000e3, description="Initial positions within this distance of the lead [m].")


class Sensing(Strict):
    """Each chaser's own GPS position and its relative-position sensor for the others."""

    gps_pos_sigma_m: Real = Field(0.0, ge=0, description="Own GPS position noise, 1-sigma per axis [m].")
    gps_vel_sigma_m_s: Real = Field(0.0, ge=0, description="Own GPS velocity noise, 1-sigma per axis [m/s].")
    rel_pos_sigma_m: Real = Field(0.0, ge=0, description="Relative position sensor noise, 1-sigma per axis [m].")
    range_m: Real | None = Field(None, gt=0, description="Sensing range [m]; none = unlimited.")


class PotentialField(Strict):
    """Field constants: valley -a/r^6 plus ridge k exp(-r/L) per satellite (eqs. 1-3).
    Left out, they are derived from spacing_m and keep_out_m."""

    valley_a: Real | None = Field(None, gt=0, description="Valley strength a [m^6, field units].")
    ridge_k: Real | None = Field(None, gt=0, description="Ridge height k [field units].")
    ridge_length_m: Real | None = Field(None, gt=0, description="Ridge decay length L [m].")
    target_step_max_m: Real = Field(20e3, gt=0, description="Cap on the gradient step to the intermediate target [m].")
    target_velocity: Literal["circular", "true"] = Field(
        "circular", description="Intermediate target velocity: circular at its radius (eq. 4) or the true relative velocity.")


class FailureHandling(Strict):
    """How the others react to a satellite that stops navigating."""

    mode: Literal["follow", "ignore_departing", "weight_lead"] = Field(
        "follow", description="follow: treat every satellite alike (paper); ignore_departing: drop one beyond the bound; weight_lead: favour the lead.")
    departure_bound_m: Real = Field(5e3, gt=0, description="Ignore a satellite whose radius departs from the lead's by more [m].")
    lead_weight: Real = Field(1.0, gt=0, description="Weight of the lead's field relative to the others [-].")


class ClusterScenario(ScenarioBase):
    """Decentralized cluster navigation."""

    kind: Literal["cluster"] = Field("cluster", description="Scenario kind (selects the model and the runner).")
    dims: Literal[2, 3] = Field(2, description="2: co-planar (paper); 3: spatial.")
    duration_s: Real = Field(6000.0, gt=0, le=10 * 86400, description="Simulated time [s].")
    spacing_m: Real = Field(1000.0, gt=0, description="Designed distance between neighbours [m].")
    keep_out_m: Real = Field(200.0, gt=0, description="No two satellites closer than this [m] (paper: 0.2 km).")
    t_f_s: Real = Field(200.0, gt=0, description="CW transfer time to the intermediate target [s].")
    replan_s: Real = Field(30.0, gt=0, description="Re-planning interval [s].")
    output_step_s: Real = Field(10.0, gt=0, description="Interval between recorded states [s].")
    dynamics: ClusterDynamics = Field(default_factory=ClusterDynamics)
    satellites: list[Satellite] = Field(default_factory=list, max_length=1000)
    random: RandomCluster | None = Field(None, description="Random initial positions instead of (or after) the listed satellites.")
    sensing: Sensing = Field(default_factory=Sensing)
    field: PotentialField = Field(default_factory=PotentialField)
    failure: FailureHandling = Field(default_factory=FailureHandling)

    def problems(self, path: str) -> Iterator[Problem]:
        if self.keep_out_m >= self.spacing_m:
            yield Problem("keep_out_m", self.keep_out_m, f"< spacing_m ({self.spacing_m:g} m)")
        if self.replan_s > self.t_f_s:
            yield Problem("replan_s", self.replan_s, f"<= t_f_s ({self.t_f_s:g} s)")
        ratio = self.replan_s / self.dynamics.step_s
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            yield Problem("replan_s", self.replan_s, f"a whole multiple of dynamics.step_s ({self.dynamics.step_s:g} s)")
        if not self.satellites:
            yield Problem("satellites", [], "at least the lead satellite (with chasers, or a [random] table)")
            return
        leads = [i for i, s in enumerate(self.satellites) if s.role == "lead"]
        if self.satellites and len(leads) != 1:
            yield Problem("satellites", [s.role for s in self.satellites], "exactly one satellite with role = \"lead\"")
        if self.random is None and len(self.satellites) < 2:
            yield Problem("satellites", len(self.satellites), "at least two satellites")
        names: set[str] = set()
        for i, s in enumerate(self.satellites):
            p = join("satellites", i)
            if s.name in names:
                yield Problem(join(p, "name"), s.name, "a name not used by another satellite")
            names.add(s.name)
            vel = (s.vel_x_m_s, s.vel_y_m_s, s.vel_z_m_s)
            if any(v is None for v in vel) and any(v is not None for v in vel):
                yield Problem(join(p, "vel_x_m_s"), s.vel_x_m_s, "all of vel_x_m_s, vel_y_m_s, vel_z_m_s or none")
            if self.dims == 2 and (s.pos_z_m != 0.0 or (s.vel_z_m_s or 0.0) != 0.0):
                yield Problem(join(p, "pos_z_m" if s.pos_z_m != 0.0 else "vel_z_m_s"),
                              s.pos_z_m if s.pos_z_m != 0.0 else s.vel_z_m_s, "0 when dims = 2 (co-planar)")
            alt = math.sqrt(s.pos_x_m ** 2 + s.pos_y_m ** 2 + s.pos_z_m ** 2) - EARTH_RADIUS_M
            if alt < MIN_PERIGEE_ALTITUDE_M or alt > MAX_APOGEE_ALTITUDE_M:
                yield Problem(join(p, "pos_x_m"), s.pos_x_m,
                              f"a position {MIN_PERIGEE_ALTITUDE_M:.0f} to {MAX_APOGEE_ALTITUDE_M:.0f} m above the "
                              f"surface (this one is at {alt:.0f} m)")
        if self.random is not None and self.satellites and len(leads) == 1 and len(self.satellites) > self.random.count:
            yield Problem("random.count", self.random.count, f">= the {len(self.satellites)} listed satellites")
