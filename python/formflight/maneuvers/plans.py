"""Maneuver plans: what the mission sequencer flies, serializable to and from JSON.

A plan holds finite burns (start [s] from the maneuver start, on-time [s], unit thrust
direction in the chief's Hill frame, held through the burn), the total maneuver
duration [s] (the burns, then a coast to the end), the method that made it, the target
formation, the Hill-frame relative state it aims at when the maneuver ends, and the
arrival error predicted by the planning propagation.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import numpy as np

from formflight._checks import finite_non_negative, finite_positive, float_array
from formflight.fiona.settings import FormationSpec

METHODS = ("optimized", "baseline", "multi_arc")

# Arrival constraints of the paper (section 8): each position component [m] and each
# velocity component [m/s] of the arrival error.
POSITION_TOLERANCE_M = 2.5
VELOCITY_TOLERANCE_M_S = 0.1


@dataclass(frozen=True)
class Burn:
    """One finite constant-thrust burn: start [s] from the maneuver start, on-time [s],
    thrust direction (unit vector) in the chief's Hill frame.

    Raises
    ------
    ValueError
        On construction: a negative or non-finite start or on-time, or a direction that is
        not a unit vector (to 1e-6; it is renormalized).
    """

    start_s: float
    duration_s: float
    direction_hill: tuple[float, float, float]

    def __post_init__(self):
        finite_non_negative("burn.start_s", self.start_s)
        finite_non_negative("burn.duration_s", self.duration_s)
        d = float_array("burn.direction_hill", self.direction_hill, (3,))
        norm = float(np.linalg.norm(d))
        if not (abs(norm - 1.0) < 1e-6):
            raise ValueError(f"burn.direction_hill = {list(d)}: must be a unit vector (norm {norm:.6g})")
        object.__setattr__(self, "direction_hill", tuple(float(v) for v in d / norm))

    def to_core(self) -> dict:
        """The core's burn dict.

        Returns
        -------
        dict
            ``start_s``, ``duration_s`` [s] and ``direction_hill`` (list of 3 floats).

        Examples
        --------
        >>> Burn(10.0, 5.0, (1.0, 0.0, 0.0)).to_core()
        {'start_s': 10.0, 'duration_s': 5.0, 'direction_hill': [1.0, 0.0, 0.0]}
        """
        return dict(start_s=float(self.start_s), duration_s=float(self.duration_s),
                    direction_hill=[float(v) for v in self.direction_hill])

    @classmethod
    def from_dict(cls, d: dict) -> Burn:
        """The burn of a core burn dict.

        Parameters
        ----------
        d : dict
            ``start_s``, ``duration_s`` [s] and ``direction_hill`` (3 values, unit).

        Returns
        -------
        Burn
            The burn (checked).

        Examples
        --------
        >>> Burn.from_dict({"start_s": 0, "duration_s": 1, "direction_hill": [0, 0, 1]}).direction_hill
        (0.0, 0.0, 1.0)
        """
        return cls(start_s=float(d["start_s"]), duration_s=float(d["duration_s"]),
                   direction_hill=cast(tuple[float, float, float], tuple(float(v) for v in d["direction_hill"])))


@dataclass
class ManeuverPlan:
    """A reconfiguration (or separation stop) ready to fly.

    `target_rel_hill` [m, m/s] is the reference state of `target` at the maneuver end;
    `predicted_error_hill` [m, m/s] the planning propagation's arrival state minus it
    (thrust errors off). `predicted_dv_m_s` is the delta-v of the planning propagation.
    `info` holds method details (impulse times, mean motion used, optimizer figures).
    `mass_kg` is the deputy mass the on-times were planned for; `for_mass` rescales them.

    Raises
    ------
    ValueError
        On construction: a duration not > 0, an unknown method, a target state not of
        shape (6,), burns that overlap or end after the maneuver.
    """

    burns: list[Burn]
    duration_s: float
    method: str
    target: FormationSpec
    target_rel_hill: np.ndarray
    predicted_error_hill: np.ndarray
    predicted_dv_m_s: float
    info: dict = field(default_factory=dict)
    # Deputy mass the on-times were planned for [kg] (None: not recorded).
    mass_kg: float | None = None

    def __post_init__(self):
        finite_positive("plan.duration_s", self.duration_s)
        if self.method not in METHODS:
            raise ValueError(f"plan.method = {self.method!r}: must be one of {', '.join(map(repr, METHODS))}")
        self.target_rel_hill = float_array("plan.target_rel_hill", self.target_rel_hill, (6,))
        self.predicted_error_hill = np.asarray(self.predicted_error_hill, dtype=float).reshape(6)
        end = 0.0
        for k, b in enumerate(self.burns):
            if b.start_s < end - 1e-9:
                raise ValueError(f"plan.burns[{k}].start_s = {b.start_s}: must not start before the previous burn ends ({end} s)")
            end = b.start_s + b.duration_s
        if end > self.duration_s + 1e-9:
            raise ValueError(f"plan.duration_s = {self.duration_s}: the burns end at {end} s, after the maneuver")

    # ------------------------------------------------------------------ derived figures
    @property
    def on_time_s(self) -> float:
        """Total thruster on-time [s]."""
        return float(sum(b.duration_s for b in self.burns))

    @property
    def predicted_position_error_m(self) -> float:
        """Norm of the predicted arrival position error [m]."""
        return float(np.linalg.norm(self.predicted_error_hill[:3]))

    @property
    def predicted_velocity_error_m_s(self) -> float:
        """Norm of the predicted arrival velocity error [m/s]."""
        return float(np.linalg.norm(self.predicted_error_hill[3:]))

    def meets_tolerances(self, error_hill=None) -> bool:
        """Whether each arrival position component is within 2.5 m and each velocity
        component within 0.1 m/s (the paper's constraints).

        Parameters
        ----------
        error_hill : array_like, shape (6,), optional
            Arrival error [m, m/s], chief Hill frame; default `predicted_error_hill`.

        Returns
        -------
        bool
            True within both tolerances.

        Examples
        --------
        >>> from formflight.fiona.settings import FormationSpec
        >>> plan = ManeuverPlan([Burn(100.0, 20.0, (0.0, 1.0, 0.0))], 600.0, "baseline",
        ...                     FormationSpec("ato", 500.0), [0.0, 500.0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0],
        ...                     0.014, mass_kg=7.0)
        >>> plan.meets_tolerances(), plan.meets_tolerances([3.0, 0, 0, 0, 0, 0])
        (True, False)
        """
        e = self.predicted_error_hill if error_hill is None else np.asarray(error_hill, dtype=float)
        return bool(np.all(np.abs(e[:3]) <= POSITION_TOLERANCE_M) and np.all(np.abs(e[3:]) <= VELOCITY_TOLERANCE_M_S))

    def for_mass(self, mass_kg: float) -> ManeuverPlan:
        """The plan for a deputy of another mass: each on-time scaled by the mass ratio
        (the same delta-v from the same constant thrust), about the same burn centre,
        kept inside the window and in order. A plan made for a 7 kg deputy but flown at
        6.94 kg (after 50 orbits of station keeping) would otherwise deliver 0.9 % more
        delta-v: metres of arrival error after an orbit. The predicted error and dV are
        kept as planned.

        Parameters
        ----------
        mass_kg : float
            The deputy's mass at the maneuver start [kg], > 0.

        Returns
        -------
        ManeuverPlan
            The rescaled plan; `info` gains ``rescaled_from_mass_kg`` [kg].

        Raises
        ------
        ValueError
            `mass_kg` not > 0, the plan's mass not recorded, or rescaled burns that no
            longer fit the maneuver.

        Examples
        --------
        >>> from formflight.fiona.settings import FormationSpec
        >>> plan = ManeuverPlan([Burn(100.0, 20.0, (0.0, 1.0, 0.0))], 600.0, "baseline",
        ...                     FormationSpec("ato", 500.0), [0.0, 500.0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0],
        ...                     0.014, mass_kg=7.0)
        >>> plan.for_mass(6.3).burns[0].duration_s
        18.0
        """
        m = finite_positive("mass_kg", mass_kg)
        if self.mass_kg is None:
            raise ValueError("plan.mass_kg: not recorded, cannot rescale the on-times")
        k = m / self.mass_kg
        burns, end = [], 0.0
        for b in self.burns:
            d = b.duration_s * k
            s = max(b.start_s + 0.5 * b.duration_s - 0.5 * d, end)
            s = min(s, self.duration_s - d)
            if s < end:
                raise ValueError(f"mass_kg = {m!r}: the rescaled burns no longer fit the {self.duration_s} s maneuver")
            burns.append(Burn(s, d, b.direction_hill))
            end = s + d
        info = dict(self.info, rescaled_from_mass_kg=self.mass_kg)
        return ManeuverPlan(burns=burns, duration_s=self.duration_s, method=self.method, target=self.target,
                            target_rel_hill=self.target_rel_hill, predicted_error_hill=self.predicted_error_hill,
                            predicted_dv_m_s=self.predicted_dv_m_s, info=info, mass_kg=m)

    # ------------------------------------------------------------------ core and JSON
    def core_burns(self) -> list[dict]:
        """The burns as core burn dicts (`Burn.to_core`).

        Returns
        -------
        list of dict
            One per burn, in order.

        Examples
        --------
        >>> from formflight.fiona.settings import FormationSpec
        >>> plan = ManeuverPlan([Burn(100.0, 20.0, (0.0, 1.0, 0.0))], 600.0, "baseline",
        ...                     FormationSpec("ato", 500.0), [0.0, 500.0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0],
        ...                     0.014, mass_kg=7.0)
        >>> plan.core_burns()[0]["duration_s"]
        20.0
        """
        return [b.to_core() for b in self.burns]

    def to_phase(self) -> dict:
        """The core's phase dict: fly the burns, coast to the end of the maneuver.

        Returns
        -------
        dict
            ``kind = "maneuver"``, ``burns`` (core burn dicts) and ``duration_s`` [s].

        Examples
        --------
        >>> from formflight.fiona.settings import FormationSpec
        >>> plan = ManeuverPlan([Burn(100.0, 20.0, (0.0, 1.0, 0.0))], 600.0, "baseline",
        ...                     FormationSpec("ato", 500.0), [0.0, 500.0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0],
        ...                     0.014, mass_kg=7.0)
        >>> plan.to_phase()["kind"]
        'maneuver'
        """
        return dict(kind="maneuver", burns=self.core_burns(), duration_s=float(self.duration_s))

    def to_dict(self) -> dict:
        """The plan as JSON-ready values (the inverse of `from_dict`).

        Returns
        -------
        dict
            Method, ``duration_s`` [s], burns, target formation, ``target_rel_hill`` and
            ``predicted_error_hill`` [m, m/s], ``predicted_dv_m_s`` [m/s], ``on_time_s``
            [s], ``mass_kg`` [kg] and `info` (arrays as lists, non-finite floats as None).

        Examples
        --------
        >>> from formflight.fiona.settings import FormationSpec
        >>> plan = ManeuverPlan([Burn(100.0, 20.0, (0.0, 1.0, 0.0))], 600.0, "baseline",
        ...                     FormationSpec("ato", 500.0), [0.0, 500.0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0],
        ...                     0.014, mass_kg=7.0)
        >>> plan.to_dict()["on_time_s"]
        20.0
        """
        t = self.target
        return dict(
            method=self.method, duration_s=float(self.duration_s),
            burns=[b.to_core() for b in self.burns],
            target=dict(kind=t.kind, separation_m=float(t.separation_m), phase_deg=float(t.phase_deg), reference=t.reference),
            target_rel_hill=[float(v) for v in self.target_rel_hill],
            predicted_error_hill=[float(v) for v in self.predicted_error_hill],
            predicted_dv_m_s=float(self.predicted_dv_m_s),
            on_time_s=self.on_time_s, mass_kg=self.mass_kg,
            info=_jsonable(self.info),
        )

    @classmethod
    def from_dict(cls, d: dict) -> ManeuverPlan:
        """The plan of a `to_dict` dict.

        Parameters
        ----------
        d : dict
            As `to_dict` writes it (``on_time_s`` is ignored; ``info`` and ``mass_kg``
            optional).

        Returns
        -------
        ManeuverPlan
            The plan (checked).

        Raises
        ------
        ValueError
            A required key missing, or values failing the plan's checks.

        Examples
        --------
        >>> from formflight.fiona.settings import FormationSpec
        >>> plan = ManeuverPlan([Burn(100.0, 20.0, (0.0, 1.0, 0.0))], 600.0, "baseline",
        ...                     FormationSpec("ato", 500.0), [0.0, 500.0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0],
        ...                     0.014, mass_kg=7.0)
        >>> ManeuverPlan.from_dict(plan.to_dict()).burns == plan.burns
        True
        """
        for key in ("method", "duration_s", "burns", "target", "target_rel_hill", "predicted_error_hill", "predicted_dv_m_s"):
            if key not in d:
                raise ValueError(f"maneuver plan: missing key {key!r}")
        return cls(burns=[Burn.from_dict(b) for b in d["burns"]], duration_s=float(d["duration_s"]),
                   method=str(d["method"]), target=FormationSpec(**d["target"]),
                   target_rel_hill=np.asarray(d["target_rel_hill"], dtype=float),
                   predicted_error_hill=np.asarray(d["predicted_error_hill"], dtype=float),
                   predicted_dv_m_s=float(d["predicted_dv_m_s"]), info=dict(d.get("info", {})),
                   mass_kg=None if d.get("mass_kg") is None else float(d["mass_kg"]))

    def to_json(self) -> str:
        """The plan as JSON text (`to_dict`, indented).

        Returns
        -------
        str
            The JSON.

        Examples
        --------
        >>> from formflight.fiona.settings import FormationSpec
        >>> plan = ManeuverPlan([Burn(100.0, 20.0, (0.0, 1.0, 0.0))], 600.0, "baseline",
        ...                     FormationSpec("ato", 500.0), [0.0, 500.0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0],
        ...                     0.014, mass_kg=7.0)
        >>> ManeuverPlan.from_json(plan.to_json()).method
        'baseline'
        """
        return json.dumps(self.to_dict(), indent=2)

    @classmethod
    def from_json(cls, text: str) -> ManeuverPlan:
        """The plan of JSON text written by `to_json`.

        Parameters
        ----------
        text : str
            The JSON.

        Returns
        -------
        ManeuverPlan
            The plan.

        Raises
        ------
        ValueError
            Not JSON (json.JSONDecodeError), a key missing, or values failing the checks.

        Examples
        --------
        >>> plan = ManeuverPlan.from_json(open("plan.json").read())  # doctest: +SKIP
        """
        return cls.from_dict(json.loads(text))

    def save(self, path) -> Path:
        """Write the plan as JSON (`to_json`).

        Parameters
        ----------
        path : str or pathlib.Path
            The file, overwritten.

        Returns
        -------
        pathlib.Path
            The file.

        Examples
        --------
        >>> plan.save("plan.json")  # doctest: +SKIP
        """
        p = Path(path)
        p.write_text(self.to_json())
        return p

    @classmethod
    def load(cls, path) -> ManeuverPlan:
        """Read a plan written by `save`.

        Parameters
        ----------
        path : str or pathlib.Path
            The JSON file.

        Returns
        -------
        ManeuverPlan
            The plan.

        Examples
        --------
        >>> plan = ManeuverPlan.load("plan.json")  # doctest: +SKIP
        """
        return cls.from_json(Path(path).read_text())


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return v if math.isfinite(v) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    return x
