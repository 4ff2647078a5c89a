"""Where the chief's initial state can come from besides osculating elements: a TLE
(SGP4, TEME -> GCRF), a Cartesian GCRF state, or a CCSDS OEM/OPM file. Each gives the
GCRF state at the scenario epoch; runners start from it (via osculating elements of the
same gravitational parameter, which give the state back to well under a millimetre)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
from pydantic import Field

from formflight.scenario.common import (
    EARTH_MU_M3_S2,
    EARTH_RADIUS_M,
    MAX_APOGEE_ALTITUDE_M,
    MIN_PERIGEE_ALTITUDE_M,
    ChiefOrbit,
    Problem,
    Real,
    Strict,
    join,
)

# SGP4 degrades by about a kilometre a day away from the TLE epoch.
MAX_TLE_AGE_DAYS = 30.0
SOURCES = ("tle", "gcrf", "ndm")


class TleChief(Strict):
    """A two-line element set; the state is SGP4's at the scenario epoch, rotated TEME -> GCRF."""

    line1: str = Field(..., min_length=69, max_length=69, description="TLE line 1 (69 characters).")
    line2: str = Field(..., min_length=69, max_length=69, description="TLE line 2 (69 characters).")

    def problems(self, path: str) -> Iterator[Problem]:
        """Both lines must be TLE lines 1 and 2 with valid checksums.

        Parameters
        ----------
        path : str
            Dotted location of this table in the scenario file ("" at the top).

        Yields
        ------
        Problem
            Each rule broken: the key's path, its value and what is allowed.
        """
        from formflight.teme import tle_checksum_ok

        for key, line, first in (("line1", self.line1, "1"), ("line2", self.line2, "2")):
            if not line.startswith(first + " ") or not tle_checksum_ok(line):
                yield Problem(join(path, key), line, f"a TLE line {first} with a valid checksum in column 69")


class GcrfChief(Strict):
    """The chief's Cartesian state in GCRF at the scenario epoch."""

    pos_gcrf_x_m: Real = Field(..., description="Position, GCRF x [m].")
    pos_gcrf_y_m: Real = Field(..., description="Position, GCRF y [m].")
    pos_gcrf_z_m: Real = Field(..., description="Position, GCRF z [m].")
    vel_gcrf_x_m_s: Real = Field(..., description="Velocity, GCRF x [m/s].")
    vel_gcrf_y_m_s: Real = Field(..., description="Velocity, GCRF y [m/s].")
    vel_gcrf_z_m_s: Real = Field(..., description="Velocity, GCRF z [m/s].")
    epoch_utc: str | None = Field(None, description="Epoch of the state, ISO 8601 UTC; if given it must be "
                                                    "the scenario's epoch (states are not propagated).")

    def vector(self) -> np.ndarray:
        """The GCRF state as an array.

        Returns
        -------
        numpy.ndarray
            State, shape (6,) [m, m/s].
        """
        return np.array([self.pos_gcrf_x_m, self.pos_gcrf_y_m, self.pos_gcrf_z_m,
                         self.vel_gcrf_x_m_s, self.vel_gcrf_y_m_s, self.vel_gcrf_z_m_s])


class NdmChief(Strict):
    """A CCSDS OEM or OPM (KVN); the state at the scenario epoch is taken from it."""

    file: str = Field(..., min_length=1, description="Path of the .oem or .opm file (relative to the "
                                                     "working directory).")
    object_name: str | None = Field(None, description="OBJECT_NAME to take (default: the file's only one).")


class SourceProblem(ValueError):
    """A chief source that does not resolve: the key, its value, what is allowed."""

    def __init__(self, path: str, value: Any, allowed: str) -> None:
        self.path, self.value, self.allowed = path, value, allowed
        super().__init__(f"{path} = {value!r}: allowed: {allowed}")


def _same_instant(a: str, b: str) -> bool:
    from formflight.io.epochs import parse_epoch

    return abs(int((parse_epoch(a) - parse_epoch(b)).astype("int64"))) <= 1000  # 1 us


def source_of(chief: Any) -> str | None:
    """Which source gives the chief's state.

    Parameters
    ----------
    chief : Chief
        The scenario's [chief] table.

    Returns
    -------
    {"tle", "gcrf", "ndm"} or None
        The source table, or None for osculating elements.
    """
    for name in SOURCES:
        if getattr(chief, name, None) is not None:
            return name
    return None


def source_state_gcrf(chief: Any, epoch_utc: str) -> np.ndarray:
    """GCRF state of a chief given by a source, at the scenario epoch.

    Parameters
    ----------
    chief : Chief
        The scenario's [chief] table.
    epoch_utc : str
        The scenario epoch as a UTC label.

    Returns
    -------
    numpy.ndarray
        State, shape (6,) [m, m/s].

    Raises
    ------
    ValueError
        Naming the key: a TLE too far from the epoch, a state at another epoch, a file
        without a state at the epoch.
    """
    src = source_of(chief)
    if src == "tle":
        from formflight.io.epochs import parse_epoch
        from formflight.teme import tle_epoch_utc, tle_state_gcrf

        tle_epoch = tle_epoch_utc(chief.tle.line1, chief.tle.line2)
        age_days = abs(float((parse_epoch(epoch_utc) - parse_epoch(tle_epoch)).astype("int64"))) * 1e-9 / 86400
        if age_days > MAX_TLE_AGE_DAYS:
            raise SourceProblem("epoch", epoch_utc, f"within {MAX_TLE_AGE_DAYS:g} days of the TLE's epoch "
                                f"{tle_epoch} (it is {age_days:.1f} days away)")
        return tle_state_gcrf(chief.tle.line1, chief.tle.line2, epoch_utc)
    if src == "gcrf":
        g = chief.gcrf
        if g.epoch_utc is not None and not _same_instant(g.epoch_utc, epoch_utc):
            raise SourceProblem("chief.gcrf.epoch_utc", g.epoch_utc, f"the scenario's epoch, {epoch_utc!r} UTC "
                                "(the state is not propagated to it)")
        return g.vector()
    if src == "ndm":
        return _ndm_state(chief.ndm, epoch_utc)
    raise ValueError("chief: no state source (tle, gcrf or ndm) given")


def _ndm_pick(ndm: NdmChief, epoch_utc: str):
    """The file's state at the scenario epoch (an NdmState)."""
    from formflight.io.ndm_read import read_ndm_states

    states = read_ndm_states(ndm.file)
    names = sorted({s.object_name for s in states})
    if ndm.object_name is not None:
        states = [s for s in states if s.object_name == ndm.object_name]
        if not states:
            raise SourceProblem("chief.ndm.object_name", ndm.object_name, f"one of {', '.join(names)}")
    elif len(names) > 1:
        raise SourceProblem("chief.ndm.object_name", None, f"one of {', '.join(names)} (the file holds "
                            "several objects)")
    at = [s for s in states if _same_instant(s.epoch_utc, epoch_utc)]
    if not at:
        raise SourceProblem("epoch", epoch_utc, f"the epoch of a state in chief.ndm.file (it spans "
                            f"{states[0].epoch_utc} to {states[-1].epoch_utc})")
    return at[-1]  # at a segment break, the later segment's state (after an impulse)


def _ndm_state(ndm: NdmChief, epoch_utc: str) -> np.ndarray:
    s = _ndm_pick(ndm, epoch_utc)
    if s.ref_frame == "TEME":
        from formflight.teme import gcrf_from_teme_matrix

        m = gcrf_from_teme_matrix(epoch_utc)
        return np.concatenate([m @ s.state[:3], m @ s.state[3:]])
    return s.state


def source_frame(chief: Any, epoch_utc: str) -> str:
    """The inertial frame realisation the chief's state is given in.

    GCRF for a TLE or a GCRF state, the file's REF_FRAME for an OEM/OPM (TEME becomes GCRF),
    EME2000 for elements (the realisation formflight's validation data use).

    Parameters
    ----------
    chief : Chief
        The scenario's [chief] table.
    epoch_utc : str
        The scenario epoch as a UTC label.

    Returns
    -------
    str
        "GCRF", "ICRF", "EME2000", ...
    """
    src = source_of(chief)
    if src in ("tle", "gcrf"):
        return "GCRF"
    if src == "ndm":
        frame = _ndm_pick(chief.ndm, epoch_utc).ref_frame
        return "GCRF" if frame == "TEME" else frame
    return "EME2000"


def scenario_epoch_utc(scenario: Any) -> str:
    """The scenario's epoch (`epoch` in `time_scale`) as a UTC label.

    Parameters
    ----------
    scenario : ScenarioBase
        A scenario with ``epoch`` (and ``time_scale``, default UTC).

    Returns
    -------
    str
        ``YYYY-MM-DDThh:mm:ss.fffffffff``, UTC.
    """
    from formflight.io.epochs import utc_epoch

    return utc_epoch(scenario.epoch, getattr(scenario, "time_scale", "UTC"))


def source_problems(scenario: Any) -> Iterator[Problem]:
    """Checks of a source-given chief that need the scenario epoch.

    The state resolves, and its orbit lies in the range the force models suit.

    Parameters
    ----------
    scenario : ScenarioBase
        The scenario.

    Yields
    ------
    Problem
        Each rule broken.
    """
    chief = getattr(scenario, "chief", None)
    src = source_of(chief) if chief is not None else None
    if src is None:
        return
    if src in ("tle", "ndm") and "epoch" not in scenario.model_fields_set:
        yield Problem("epoch", None, f"the start epoch (required with chief.{src}: the state is "
                                         "taken at it)")
        return
    try:
        x = source_state_gcrf(chief, scenario_epoch_utc(scenario))
    except SourceProblem as exc:
        yield Problem(exc.path, exc.value, exc.allowed)
        return
    except ValueError as exc:
        yield Problem(f"chief.{src}", None, str(exc))
        return
    r, v = np.linalg.norm(x[:3]), np.linalg.norm(x[3:])
    energy = 0.5 * v * v - EARTH_MU_M3_S2 / r
    h = np.linalg.norm(np.cross(x[:3], x[3:]))
    if not (energy < 0 and h > 0):
        yield Problem(f"chief.{src}", None, "a closed orbit (this state escapes or is radial)")
        return
    a = -EARTH_MU_M3_S2 / (2 * energy)
    e = float(np.sqrt(max(0.0, float(1 - h * h / (EARTH_MU_M3_S2 * a)))))
    perigee, apogee = a * (1 - e) - EARTH_RADIUS_M, a * (1 + e) - EARTH_RADIUS_M
    if perigee < MIN_PERIGEE_ALTITUDE_M:
        yield Problem(f"chief.{src}", None, f"perigee altitude >= {MIN_PERIGEE_ALTITUDE_M:.0f} m (this state's "
                                            f"is {perigee:.0f} m)")
    elif apogee > MAX_APOGEE_ALTITUDE_M:
        yield Problem(f"chief.{src}", None, f"apogee altitude <= {MAX_APOGEE_ALTITUDE_M:.0f} m (this state's "
                                            f"is {apogee:.0f} m)")


class Chief(ChiefOrbit):
    """The chief's orbit at the scenario epoch: elements, or one of tle, gcrf, ndm.

    Osculating elements are altitude_m or a_m with e, inc_deg, raan_deg, argp_deg, nu_deg;
    otherwise exactly one of the tables tle, gcrf, ndm gives the state."""

    tle: TleChief | None = Field(None, description="Start from a TLE (SGP4 at the scenario epoch, TEME -> GCRF).")
    gcrf: GcrfChief | None = Field(None, description="Start from a Cartesian GCRF state at the scenario epoch.")
    ndm: NdmChief | None = Field(None, description="Start from the state at the scenario epoch in a CCSDS "
                                                   "OEM or OPM file.")

    def problems(self, path: str) -> Iterator[Problem]:
        """Exactly one source of the chief's orbit, and the elements' rules.

        Parameters
        ----------
        path : str
            Dotted location of this table in the scenario file ("" at the top).

        Yields
        ------
        Problem
            Each rule broken: the key's path, its value and what is allowed.
        """
        given = [k for k in SOURCES if getattr(self, k) is not None]
        sized = self.altitude_m is not None or self.a_m is not None
        if len(given) + int(sized) > 1:
            names = (["altitude_m/a_m"] if sized else []) + given
            yield Problem(join(path, given[-1]), "a table", f"only one of altitude_m/a_m, tle, gcrf, ndm "
                                                            f"(this chief gives {', '.join(names)})")
            return
        if not given and not sized:
            yield Problem(join(path, "altitude_m"), None,
                          "the chief's orbit: altitude_m or a_m (with e, inc_deg, ...), or a [chief.tle], "
                          "[chief.gcrf] or [chief.ndm] table")
            if self.e >= 1.0:
                yield Problem(join(path, "e"), self.e, "0 <= e < 1 (closed orbits only)")
            return
        if given:
            elements = sorted(set(self.model_fields_set) & {"e", "inc_deg", "raan_deg", "argp_deg", "nu_deg"})
            for key in elements:
                yield Problem(join(path, key), getattr(self, key), f"no element keys with chief.{given[0]} "
                                                                   "(the state comes from it)")
            return
        yield from super().problems(path)


def default_chief() -> Chief:
    """The chief of a scenario without a [chief] table: 650 km, e = 0.001, i = 98 deg.

    Returns
    -------
    Chief
        The default chief.
    """
    return Chief(altitude_m=650e3)
