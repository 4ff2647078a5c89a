"""Force-model settings: zonal gravity and drag (SI units)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from formflight import _core
from formflight._checks import finite_non_negative, finite_positive

# EGM2008 (Pavlis et al. 2012), tide-free, from the core (astro/constants.rs).
_EGM2008_GM = _core.EGM2008_GM_M3_S2
_EGM2008_RADIUS = _core.EGM2008_RADIUS_M
# Standard gravity, turning a specific impulse into an exhaust velocity [m/s^2].
STANDARD_GRAVITY_M_S2 = _core.STANDARD_GRAVITY_M_S2


@dataclass(frozen=True)
class Gravity:
    """Point mass plus zonal harmonics.

    mu: gravitational parameter [m^3/s^2]; radius: reference equatorial radius [m];
    zonal: (J2, J3, ..., Jn) [-], empty for point mass.
    """

    mu: float = _EGM2008_GM
    radius: float = _EGM2008_RADIUS
    zonal: tuple[float, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        object.__setattr__(self, "mu", finite_positive("mu", self.mu))
        object.__setattr__(self, "radius", finite_positive("radius", self.radius))
        zs = tuple(float(z) for z in self.zonal)
        for k, z in enumerate(zs):
            if not math.isfinite(z):
                raise ValueError(f"zonal[{k}] (J{k + 2}) = {z}: must be finite")
        if len(zs) > 30:
            raise ValueError(f"zonal: {len(zs)} coefficients is not allowed; at most 30 (J2..J31)")
        object.__setattr__(self, "zonal", zs)

    @classmethod
    def egm2008(cls, degree: int = 6) -> Gravity:
        """EGM2008 truncated at zonal degree `degree`.

        Parameters
        ----------
        degree : int
            1 (point mass) to 6 (J2..J6).

        Returns
        -------
        Gravity
            GM, radius and zonal coefficients of EGM2008.

        Raises
        ------
        ValueError
            A degree outside 1..6.

        Examples
        --------
        >>> from formflight.gravity import Gravity
        >>> len(Gravity.egm2008(6).zonal)  # J2..J6
        5
        """
        if not isinstance(degree, int) or not 1 <= degree <= 6:
            raise ValueError(f"degree = {degree!r}: must be an integer from 1 (point mass) to 6 (J2..J6)")
        return cls(_EGM2008_GM, _EGM2008_RADIUS, tuple(_core.EGM2008_ZONAL)[: degree - 1])

    @classmethod
    def point_mass(cls) -> Gravity:
        """EGM2008's GM and radius with no zonal terms.

        Returns
        -------
        Gravity
            A point-mass Earth.
        """
        return cls(_EGM2008_GM, _EGM2008_RADIUS, ())


@dataclass(frozen=True)
class Drag:
    """Drag with ballistic coefficient m/(C_D A) [kg/m^2].

    atmosphere: "vallado" (piecewise exponential, Vallado Table 8-4) or a tuple
    (rho0_kg_m3, h0_m, scale_height_m) for one exponential layer.
    """

    ballistic_coeff_kg_m2: float
    atmosphere: str | tuple[float, float, float] = "vallado"

    def __post_init__(self) -> None:
        finite_positive("ballistic_coeff_kg_m2", self.ballistic_coeff_kg_m2)
        if isinstance(self.atmosphere, str):
            if self.atmosphere != "vallado":
                raise ValueError(f"atmosphere = {self.atmosphere!r}: must be \"vallado\" or (rho0_kg_m3, h0_m, scale_height_m)")
        else:
            rho0, h0, hs = self.atmosphere
            finite_non_negative("rho0_kg_m3", rho0)
            if not math.isfinite(h0):
                raise ValueError(f"h0_m = {h0}: must be finite")
            finite_positive("scale_height_m", hs)

    def to_core(self):
        """The drag as the core reads it.

        Returns
        -------
        tuple
            (ballistic_coeff_kg_m2, atmosphere): atmosphere None for Vallado's table, else
            (rho0_kg_m3, h0_m, scale_height_m).
        """
        atm = None if isinstance(self.atmosphere, str) else tuple(float(v) for v in self.atmosphere)
        return (float(self.ballistic_coeff_kg_m2), atm)
