"""Building blocks shared by every scenario kind: strict models, finite numbers, the chief
orbit, the force model settings and the problem type that names field, value and range."""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from formflight import _core

# EGM2008 values, from the core (astro/constants.rs).
EARTH_RADIUS_M = _core.EGM2008_RADIUS_M
EARTH_MU_M3_S2 = _core.EGM2008_GM_M3_S2
# Perigee and apogee altitudes the force models are built for: below ~100 km an orbit decays
# within a revolution; above ~2000 km the zonal-only gravity and the exponential atmosphere
# are no longer the dominant terms (third bodies, resonances) and the defaults stop being LEO.
MIN_PERIGEE_ALTITUDE_M = 100e3
MAX_APOGEE_ALTITUDE_M = 2000e3

SCHEMA_VERSION: Literal[1] = 1


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a scenario: where (dotted path), the value, what is allowed."""

    path: str
    value: Any
    allowed: str

    def line(self) -> str:
        """The problem as one line of an error message.

        Returns
        -------
        str
            ``path: value V: allowed: ...``.
        """
        return f"{self.path or '<file>'}: value {_show(self.value)}: allowed: {self.allowed}"


def _show(value: Any) -> str:
    if isinstance(value, float):
        return repr(value)
    # One short line whatever the input: long strings and tables are cut, newlines escaped.
    text = repr(value)
    if isinstance(value, (dict, list)):
        return text if len(text) <= 60 else text[:57] + "..."
    return text if len(text) <= 80 else f"{text[:60]}... ({len(text)} characters)"


def _whole(value: Any) -> Any:
    # TOML writers often emit 50.0 for 50; accept whole floats, leave the rest to strict int.
    if isinstance(value, float) and math.isfinite(value) and value.is_integer():
        return int(value)
    return value


Whole = Annotated[int, BeforeValidator(_whole)]
Real = float  # finite by the model config (allow_inf_nan=False)


def _tuple_as_list(value: Any) -> Any:
    # A file gives arrays as lists, a script often as tuples; strict mode takes only one.
    return list(value) if isinstance(value, tuple) else value


# Lists of exactly two or three finite numbers (a tuple is accepted too).
RealPair = Annotated[list[Real], BeforeValidator(_tuple_as_list), Field(min_length=2, max_length=2)]
RealTriple = Annotated[list[Real], BeforeValidator(_tuple_as_list), Field(min_length=3, max_length=3)]


class Strict(BaseModel):
    """Base of every scenario table: unknown keys rejected, no string->number coercion,
    NaN and infinity rejected, assignment re-validated."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False,
                              validate_assignment=True, validate_default=False)

    def problems(self, path: str) -> Iterator[Problem]:
        """Cross-field checks of this table (none unless a table adds them).

        Parameters
        ----------
        path : str
            Dotted location of this table in the scenario file ("" at the top).

        Yields
        ------
        Problem
            Each rule broken: the key's path, its value and what is allowed.
        """
        return iter(())

    def model_copy(self, *, update: Mapping[str, Any] | None = None, deep: bool = False):
        """A copy with `update` applied and checked like a file.

        Each key and the rules across keys are checked (pydantic's own model_copy skips
        validation).

        Parameters
        ----------
        update : mapping, optional
            Keys to change and their values.
        deep : bool
            Copy nested tables too.

        Returns
        -------
        Strict
            The copy, of the same type.

        Raises
        ------
        pydantic.ValidationError
            An update that breaks a rule, naming its key.
        """
        copy = super().model_copy(update=update, deep=deep)
        if not update:
            return copy
        return type(self).model_validate(copy.model_dump())


def join(path: str, key: str | int) -> str:
    """A dotted key path.

    Parameters
    ----------
    path : str
        Path of the parent ("" at the top).
    key : str or int
        Key or index below it.

    Returns
    -------
    str
        ``path.key``, or ``key`` at the top.

    Examples
    --------
    >>> from formflight.scenario.common import join
    >>> join("chief", "a_m")
    'chief.a_m'
    """
    return f"{path}.{key}" if path else str(key)


def _lookup(data: Any, dotted: str) -> Any:
    cur = data
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return None
        cur = cur[part]
    return cur


def core_problems(config: dict, path: str, *, skip: str = "", strip: str = "",
                  check: str = "spacecraft_problems") -> Iterator[Problem]:
    """The core's cross-key problems of a configuration, as Problems.

    Parameters
    ----------
    config : dict
        A ``to_core()`` dict.
    path : str
        Dotted location the keys are reported under.
    skip : str
        Leave out keys starting with this.
    strip : str
        Cut this from the front of the keys.
    check : str
        The core's check to call (a ``formflight._core`` function name).

    Yields
    ------
    Problem
        Each rule broken, with the value the model holds.
    """
    for key, _shown, allowed in getattr(_core, check)(json.dumps(config)):
        if skip and key.startswith(skip):
            continue
        value = _lookup(config, key)
        if strip and key.startswith(strip):
            key = key[len(strip):]
        yield Problem(join(path, key), value, allowed)


class ChiefOrbit(Strict):
    """Osculating Keplerian elements of the chief at the scenario epoch."""

    altitude_m: Real | None = Field(None, description="Semi-major axis minus the equatorial radius [m]; give this or a_m.")
    a_m: Real | None = Field(None, gt=0, description="Semi-major axis [m]; give this or altitude_m.")
    e: Real = Field(0.001, ge=0, description="Eccentricity [-], 0 <= e < 1.")
    inc_deg: Real = Field(98.0, ge=0, le=180, description="Inclination [deg].")
    raan_deg: Real = Field(0.0, ge=-360, le=360, description="Right ascension of the ascending node [deg].")
    argp_deg: Real = Field(0.0, ge=-360, le=360, description="Argument of periapsis [deg].")
    nu_deg: Real = Field(0.0, ge=-360, le=360, description="True anomaly [deg].")

    def semi_major_axis_m(self) -> float:
        """Osculating semi-major axis: `a_m`, else Earth's radius plus `altitude_m`.

        Returns
        -------
        float
            Semi-major axis [m].
        """
        if self.a_m is not None:
            return self.a_m
        return EARTH_RADIUS_M + (650e3 if self.altitude_m is None else self.altitude_m)

    def period_s(self) -> float:
        """Keplerian period of the osculating semi-major axis.

        Returns
        -------
        float
            Period [s].
        """
        a = self.semi_major_axis_m()
        return 2 * math.pi * math.sqrt(a**3 / EARTH_MU_M3_S2)

    def mean_motion_rad_s(self) -> float:
        """Mean motion of the osculating semi-major axis (the core's ChiefOrbit too).

        Returns
        -------
        float
            Mean motion [rad/s].
        """
        return math.sqrt(EARTH_MU_M3_S2 / self.semi_major_axis_m() ** 3)

    def problems(self, path: str) -> Iterator[Problem]:
        # The rule is the core's (config/spacecraft.rs), shared by every kind with a chief.
        """The core's rules across the chief orbit's keys.

        Parameters
        ----------
        path : str
            Dotted location of this table in the scenario file ("" at the top).

        Yields
        ------
        Problem
            Each rule broken: the key's path, its value and what is allowed.
        """
        yield from core_problems({"chief": self.model_dump(include=set(ChiefOrbit.model_fields))}, path,
                                 strip="chief.", check="chief_orbit_problems")


class Dynamics(Strict):
    """Truth force model and integration."""

    gravity_degree: Whole = Field(6, ge=1, le=6, description="Zonal degree: 1 point mass, 2 J2, ..., 6 J2..J6 [-].")
    drag: bool = Field(False, description="Atmospheric drag on (piecewise-exponential atmosphere).")
    ballistic_coeff_kg_m2: Real = Field(80.0, gt=0, description="Ballistic coefficient m/(C_D A) [kg/m^2], used with drag.")
    step_s: Real = Field(1.0, gt=0, le=60, description="Fixed RK4 integration step [s].")


class RelativeState(Strict):
    """Deputy relative to the chief in the chief's Hill frame (x radial, z orbit normal),
    velocity as seen in the rotating frame."""

    rel_pos_hill_x_m: Real = Field(0.0, description="Relative position, Hill x (radial) [m].")
    rel_pos_hill_y_m: Real = Field(0.0, description="Relative position, Hill y (along-track) [m].")
    rel_pos_hill_z_m: Real = Field(0.0, description="Relative position, Hill z (orbit normal) [m].")
    rel_vel_hill_x_m_s: Real = Field(0.0, description="Relative velocity in the rotating Hill frame, x (radial) [m/s].")
    rel_vel_hill_y_m_s: Real = Field(0.0, description="Relative velocity in the rotating Hill frame, y (along-track) [m/s].")
    rel_vel_hill_z_m_s: Real = Field(0.0, description="Relative velocity in the rotating Hill frame, z (orbit normal) [m/s].")

    def vector(self) -> list[float]:
        """The relative state as a list.

        Returns
        -------
        list of float
            [x, y, z, vx, vy, vz] in the chief's Hill frame [m, m/s].
        """
        return [self.rel_pos_hill_x_m, self.rel_pos_hill_y_m, self.rel_pos_hill_z_m,
                self.rel_vel_hill_x_m_s, self.rel_vel_hill_y_m_s, self.rel_vel_hill_z_m_s]
