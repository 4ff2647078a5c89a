"""What a mission flies, phase by phase."""

from __future__ import annotations

from dataclasses import dataclass

from formflight._checks import finite_non_negative, finite_positive
from formflight.fiona.settings import FormationSpec


@dataclass(frozen=True)
class SeparationPhase:
    """Spring separation (section 3): each spacecraft gets `dv_each_m_s` in opposite
    directions, `along_track_m_s` of it along-track and the rest along the orbit normal;
    after `coast_orbits` the deputy stops the drift into the first formation."""

    name: str = "Separation"
    dv_each_m_s: float = 0.08
    along_track_m_s: float = 0.026
    coast_orbits: float = 1.0
    method: str = "optimized"
    transfer_orbits: float = 1.0
    max_overshoot_m: float = 10.0

    def __post_init__(self):
        finite_positive("separation.dv_each_m_s", self.dv_each_m_s)
        finite_non_negative("separation.along_track_m_s", self.along_track_m_s)
        if self.along_track_m_s > self.dv_each_m_s:
            raise ValueError(f"separation.along_track_m_s = {self.along_track_m_s}: must not exceed dv_each_m_s = {self.dv_each_m_s}")
        finite_positive("separation.coast_orbits", self.coast_orbits)
        finite_positive("separation.transfer_orbits", self.transfer_orbits)
        finite_positive("separation.max_overshoot_m", self.max_overshoot_m)
        _check_method("separation.method", self.method)


@dataclass(frozen=True)
class FormationPhase:
    """Station keeping in one formation for a whole number of orbits."""

    formation: FormationSpec
    orbits: int = 50
    name: str = ""

    def __post_init__(self):
        if not isinstance(self.orbits, int) or isinstance(self.orbits, bool) or self.orbits < 1:
            raise ValueError(f"formation.orbits = {self.orbits!r}: must be a whole number >= 1")
        if not self.name:
            f = self.formation
            object.__setattr__(self, "name", f"{f.separation_m:g} m {f.kind.upper()}")


@dataclass(frozen=True)
class ReconfigurationPhase:
    """Maneuver from the formation before to the formation after, planned with `method`
    ("optimized": eq. 28 with SQP-chosen burn times; "baseline": impulsive HCW)."""

    method: str = "optimized"
    name: str = ""
    transfer_orbits: float = 1.0
    midcourse: bool = True
    max_overshoot_m: float = 2.5

    def __post_init__(self):
        _check_method("reconfiguration.method", self.method)
        finite_positive("reconfiguration.transfer_orbits", self.transfer_orbits)
        finite_positive("reconfiguration.max_overshoot_m", self.max_overshoot_m)


def _check_method(field_name: str, m: str) -> None:
    if m not in ("optimized", "baseline"):
        raise ValueError(f"{field_name} = {m!r}: must be \"optimized\" or \"baseline\"")


@dataclass(frozen=True)
class MissionSpec:
    name: str
    phases: tuple

    def __post_init__(self):
        phases = tuple(self.phases)
        if not phases:
            raise ValueError("phases: must list at least one phase")
        for k, p in enumerate(phases):
            if not isinstance(p, (SeparationPhase, FormationPhase, ReconfigurationPhase)):
                raise ValueError(f"phases[{k}] = {p!r}: must be a separation, formation or reconfiguration phase")
            if isinstance(p, SeparationPhase) and k != 0:
                raise ValueError(f"phases[{k}]: a separation can only be the first phase")
            if isinstance(p, ReconfigurationPhase):
                before = phases[k - 1] if k > 0 else None
                after = phases[k + 1] if k + 1 < len(phases) else None
                if not isinstance(before, FormationPhase) or not isinstance(after, FormationPhase):
                    raise ValueError(f"phases[{k}]: a reconfiguration must stand between two formations")
            if isinstance(p, SeparationPhase) and (len(phases) < 2 or not isinstance(phases[1], FormationPhase)):
                raise ValueError("phases[1]: a separation must be followed by a formation")
        object.__setattr__(self, "phases", phases)


def canx45_mission(orbits_per_formation: int = 50, method: str = "optimized") -> MissionSpec:
    """Section 3: separation; 1000 m ATO; 500 m ATO; 50 m PCO; 100 m PCO, with a
    reconfiguration between each, `orbits_per_formation` orbits each."""
    n = orbits_per_formation
    f = [FormationSpec("ato", 1000.0), FormationSpec("ato", 500.0), FormationSpec("pco", 50.0), FormationSpec("pco", 100.0)]
    names = ["ATO -> ATO", "ATO -> PCO", "PCO -> PCO"]
    phases = [SeparationPhase(method=method), FormationPhase(f[0], n)]
    for k in range(1, 4):
        phases += [ReconfigurationPhase(method, names[k - 1]), FormationPhase(f[k], n)]
    return MissionSpec("canx45", tuple(phases))
