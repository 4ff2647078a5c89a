"""The `[truth]` table: the force model of the simulated world, chosen apart from the
onboard J2..J6 model the flight software carries (EKF prediction, references, planning).

Absent, the truth is the `[dynamics]` zonal model. Present, the truth stepping applies the
EGM2008 field to `gravity_degree` x `gravity_order`, the Sun and Moon, drag and solar
radiation pressure on a cannonball or on the 20 cm cube's six facets at the spacecraft's
attitude, the deputy's mass falling as it spends propellant, in the real sky of the
scenario's `epoch` (docs/models/truth_and_onboard_models.md).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from formflight.scenario.common import Real, Strict, Whole

# Highest degree of the EGM2008 coefficients shipped in the core.
EGM2008_MAX_DEGREE = 70


class Truth(Strict):
    """Truth force model: gravity field, third bodies, drag, radiation pressure, surfaces."""

    gravity_degree: Whole = Field(20, ge=0, le=EGM2008_MAX_DEGREE, description="EGM2008 degree n of the truth's gravity field [-].")
    gravity_order: Whole = Field(20, ge=0, le=EGM2008_MAX_DEGREE, description="EGM2008 order m <= n [-].")
    sun: bool = Field(True, description="Sun point-mass attraction.")
    moon: bool = Field(True, description="Moon point-mass attraction.")
    drag: Literal["none", "harris_priester", "exponential"] = Field(
        "harris_priester", description="Atmosphere: Harris-Priester (diurnal bulge) or Vallado's exponential table.")
    harris_priester_exponent: Real = Field(6.0, ge=2, le=12, description="Harris-Priester cos^n exponent n (2 low inclination, 6 polar) [-].")
    srp: bool = Field(True, description="Solar radiation pressure.")
    shadow: bool = Field(True, description="Conical Earth shadow (penumbra) on the radiation pressure.")
    area_model: Literal["cube", "cannonball"] = Field("cube", description="Surface: the cube's six facets at the attitude, or one area.")
    cube_edge_m: Real = Field(0.2, gt=0, le=10, description="Cube edge (CanX-4&5: 0.2 m) [m].")
    area_m2: Real = Field(0.04, gt=0, le=100, description="Cannonball area [m^2].")
    drag_coefficient: Real = Field(2.2, ge=0, le=5, description="Drag coefficient C_D [-].")
    reflectivity_coefficient: Real = Field(1.3, ge=1, le=2, description="Cannonball radiation-pressure coefficient C_R [-].")
    specular_reflectivity: Real = Field(0.1, ge=0, le=1, description="Facet specular reflectivity [-].")
    diffuse_reflectivity: Real = Field(0.2, ge=0, le=1, description="Facet diffuse reflectivity [-].")
    chief_mass_kg: Real = Field(6.5, gt=0, le=10_000, description="Chief mass (the chief does not thrust) [kg].")
    slow_forces_period_s: Real = Field(
        10.0, ge=0, le=60,
        description="Multirate truth: the field beyond J2..J6, Sun, Moon, density and solar flux sampled "
                    "every this many seconds and extrapolated between samples; 0 evaluates every force at "
                    "every RK4 stage [s].")

    # The rules across its keys are the core's (config/truth.rs), asked by the scenario.

    def core_dict(self) -> dict:
        """The plain dict the core's truth configuration is built from.

        Returns
        -------
        dict
            The ``[truth]`` table's keys and values.
        """
        return self.model_dump()
