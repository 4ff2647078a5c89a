"""A co-planar (2D) or 3D cluster navigating by potential fields and CW targeting
(Kimmich 2009). Positions are ECI metres in files (the paper's Table 1 gives km)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Literal

import numpy as np
from pydantic import Field

from formflight.scenario.base import ScenarioBase
from formflight.scenario.common import (
    EARTH_MU_M3_S2,
    EARTH_RADIUS_M,
    MAX_APOGEE_ALTITUDE_M,
    MIN_PERIGEE_ALTITUDE_M,
    Dynamics,
    Problem,
    Real,
    Strict,
    Whole,
    join,
)

_NAME = r"^[A-Za-z][A-Za-z0-9_]{0,31}$"


class ClusterDynamics(Dynamics):
    """Truth dynamics of the cluster: two-body by default, as in the paper."""

    gravity_degree: Whole = Field(1, ge=1, le=6, description="Zonal degree: 1 point mass (paper), up to 6 (J2..J6) [-].")

    def problems(self, path: str) -> Iterator[Problem]:
        if self.drag:
            yield Problem(join(path, "drag"), self.drag, "false (the cluster truth models gravity only)")


class Satellite(Strict):
    """One cluster member; velocity defaults to the circular velocity at its position."""

    name: str = Field(..., pattern=_NAME, description="Satellite name (column prefix).")
    role: Literal["lead", "chaser"] = Field("chaser", description="lead: flies its orbit, never maneuvers; chaser: navigates.")
    pos_x_m: Real = Field(..., description="ECI position x [m].")
    pos_y_m: Real = Field(..., description="ECI position y [m].")
    pos_z_m: Real = Field(0.0, description="ECI position z [m].")
    vel_x_m_s: Real | None = Field(None, description="ECI velocity x [m/s]; all three or none (circular orbit).")
    vel_y_m_s: Real | None = Field(None, description="ECI velocity y [m/s].")
    vel_z_m_s: Real | None = Field(None, description="ECI velocity z [m/s].")


class RandomCluster(Strict):
    """Chasers placed at random (from the run seed) around the listed lead."""

    count: Whole = Field(..., ge=1, le=1000, description="Random chasers added to the listed satellites [-].")
    radius_m: Real = Field(50e3, gt=0, le=1000e3, description="Within this distance of the lead [m].")
    min_separation_m: Real = Field(1000.0, ge=0, description="At least this far from the lead and each other [m].")


class Sensing(Strict):
    """Each chaser's own GPS and its relative-position sensor for the others (1-sigma per axis)."""

    gps_pos_sigma_m: Real = Field(5.0, ge=0, description="Own GPS position noise [m].")
    gps_vel_sigma_m_s: Real = Field(0.05, ge=0, description="Own GPS velocity noise [m/s].")
    rel_pos_sigma_m: Real = Field(1.0, ge=0, description="Relative position sensor noise [m].")
    range_m: Real | None = Field(None, gt=0, description="Sensing range [m]; left out = unlimited.")


class PotentialField(Strict):
    """Guidance field: valley -a/r^6 plus ridge k exp(-r/L) per satellite (eqs. 1-3), its
    constants derived from spacing_m and keep_out_m."""

    ridge_length_m: Real | None = Field(None, gt=0, description="Ridge decay length L [m]; left out = (spacing - keep_out)/2.")
    continuation_ratio: Real = Field(1.3, ge=0, description="Working spacing max(d, anchor distance / ratio); 0 = off [-].")
    continuation_anchor: Literal["lead", "farthest"] = Field(
        "lead", description="Distance that sets the working spacing: to the lead, or to the farthest satellite.")
    max_step_m: Real = Field(100e3, gt=0, description="Cap on the distance to the intermediate target [m].")
    max_approach_speed_m_s: Real | None = Field(
        None, gt=0, description="Approach-speed limit v_max: CW transfer time = step / v_max, between t_f_s and half "
        "an orbit, and the step ends at the peak's projection on the gradient; left out = t_f_s fixed [m/s].")
    target_velocity: Literal["comoving", "circular", "natural"] = Field(
        "comoving", description="Intermediate target velocity: moving with the cluster, circular at its radius (eq. 4), "
        "or natural (circular far from the lead, blending into comoving as the working spacing shrinks to spacing_m).")


class Failure(Strict):
    """A chaser that stops maneuvering (the paper's conclusion)."""

    satellite: str = Field(..., pattern=_NAME, description="Name of the failing chaser.")
    t_s: Real = Field(..., ge=0, description="Time it stops maneuvering [s].")
    dv_hill_x_m_s: Real = Field(0.0, description="Last impulse at the failure, its Hill x (radial) [m/s].")
    dv_hill_y_m_s: Real = Field(0.0, description="Last impulse, Hill y (along-track; < 0 starts a decay) [m/s].")
    dv_hill_z_m_s: Real = Field(0.0, description="Last impulse, Hill z (normal) [m/s].")


class Guard(Strict):
    """Not following a failed chaser: ignore a satellite that came near the lead and left."""

    bound_m: Real = Field(..., gt=0, description="Distance from the lead beyond which a returned satellite is ignored [m].")


class ClusterScenario(ScenarioBase):
    """Decentralized cluster navigation."""

    kind: Literal["cluster"] = Field("cluster", description="Scenario kind (selects the model and the runner).")
    dims: Literal[2, 3] = Field(2, description="2: co-planar guidance (paper); 3: spatial.")
    duration_s: Real = Field(10_000.0, gt=0, le=10 * 86400, description="Simulated time [s].")
    spacing_m: Real = Field(1000.0, gt=0, description="Designed distance between neighbours [m].")
    keep_out_m: Real = Field(200.0, gt=0, description="No two satellites closer than this [m] (paper: 0.2 km); < spacing_m / 2.")
    t_f_s: Real = Field(200.0, gt=0, description="CW transfer time to the intermediate target [s].")
    replan_s: Real = Field(30.0, gt=0, description="Re-planning interval [s]; a whole multiple of dynamics.step_s; one history row per plan.")
    figures: bool = Field(True, description="Write the figures (fields, distances) with the run's histories.")
    animation_frames: Whole = Field(30, ge=0, le=1000, description="Frames of the ECI animation GIF; 0 = no animation [-].")
    orbit_normal_eci_x: Real = Field(0.0, description="Orbit normal of circular starts, ECI x [-].")
    orbit_normal_eci_y: Real = Field(0.0, description="Orbit normal, ECI y [-].")
    orbit_normal_eci_z: Real = Field(1.0, description="Orbit normal, ECI z [-] (paper: the x-y plane).")
    dynamics: ClusterDynamics = Field(default_factory=ClusterDynamics)
    satellites: list[Satellite] = Field(default_factory=list, max_length=1000)
    random: RandomCluster | None = Field(None, description="Random chasers around the lead, in addition to the listed satellites.")
    sensing: Sensing = Field(default_factory=Sensing)
    field: PotentialField = Field(default_factory=PotentialField)
    failure: Failure | None = Field(None, description="A chaser that stops navigating.")
    guard: Guard | None = Field(None, description="Guidance that does not follow a failed chaser.")

    def lead_index(self) -> int:
        return next(i for i, s in enumerate(self.satellites) if s.role == "lead")

    def initial_states_eci(self, mu: float = EARTH_MU_M3_S2) -> np.ndarray:
        """(N, 6) ECI states of the listed satellites [m, m/s]; a satellite without a
        velocity is on the circular orbit through its position about the orbit normal."""
        normal = np.array([self.orbit_normal_eci_x, self.orbit_normal_eci_y, self.orbit_normal_eci_z])
        out = []
        for s in self.satellites:
            r = np.array([s.pos_x_m, s.pos_y_m, s.pos_z_m])
            if s.vel_x_m_s is None:
                along = np.cross(normal, r)
                v = math.sqrt(mu / np.linalg.norm(r)) * along / np.linalg.norm(along)
            else:
                v = np.array([s.vel_x_m_s, s.vel_y_m_s, s.vel_z_m_s])
            out.append(np.concatenate([r, v]))
        return np.array(out)

    def problems(self, path: str) -> Iterator[Problem]:
        if self.keep_out_m >= 0.5 * self.spacing_m:
            yield Problem("keep_out_m", self.keep_out_m, f"< spacing_m / 2 ({0.5 * self.spacing_m:g} m)")
        if self.replan_s > self.t_f_s:
            yield Problem("replan_s", self.replan_s, f"<= t_f_s ({self.t_f_s:g} s)")
        ratio = self.replan_s / self.dynamics.step_s
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            yield Problem("replan_s", self.replan_s, f"a whole multiple of dynamics.step_s ({self.dynamics.step_s:g} s)")
        if 0.0 < self.field.continuation_ratio < 1.0:
            yield Problem("field.continuation_ratio", self.field.continuation_ratio, "0 (off) or >= 1")
        normal = math.sqrt(self.orbit_normal_eci_x**2 + self.orbit_normal_eci_y**2 + self.orbit_normal_eci_z**2)
        if normal == 0.0:
            yield Problem("orbit_normal_eci_z", self.orbit_normal_eci_z, "a non-zero orbit normal")
        if not self.satellites:
            yield Problem("satellites", [], "at least the lead satellite (with chasers, or a [random] table)")
            return
        roles = [s.role for s in self.satellites]
        if roles.count("lead") != 1:
            yield Problem("satellites", roles, "exactly one satellite with role = \"lead\"")
        if self.random is None and len(self.satellites) < 2:
            yield Problem("satellites", len(self.satellites), "at least two satellites, or a [random] table")
        names: list[str] = []
        for i, s in enumerate(self.satellites):
            p = join("satellites", i)
            if s.name in names:
                yield Problem(join(p, "name"), s.name, "a name not used by another satellite")
            elif self.random is not None and s.name in {f"random{k + 1}" for k in range(self.random.count)}:
                yield Problem(join(p, "name"), s.name, "a name other than random1..randomN (the [random] chasers' names)")
            names.append(s.name)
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
        if self.random is not None and self.random.min_separation_m >= self.random.radius_m:
            yield Problem("random.min_separation_m", self.random.min_separation_m,
                          f"< random.radius_m ({self.random.radius_m:g} m)")
        if self.failure is not None:
            if self.failure.satellite not in names:
                yield Problem("failure.satellite", self.failure.satellite, f"the name of a listed chaser ({', '.join(names)})")
            elif self.satellites[names.index(self.failure.satellite)].role == "lead":
                yield Problem("failure.satellite", self.failure.satellite, "a chaser, not the lead")
