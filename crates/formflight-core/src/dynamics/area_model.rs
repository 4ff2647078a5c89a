//! What the spacecraft's surface presents to the flow and to sunlight: a cannonball
//! (one area, whatever the attitude) or flat plates fixed in the body (a cube's six
//! facets for CanX-4&5), and the surface coefficients of drag and radiation pressure.
//!
//! Plates follow Montenbruck & Gill (2000), sec. 3.4.1 (eq. 3.76): a plate of area A and
//! outward normal n, lit at cos(theta) = n.e > 0 from the unit Sun direction e, feels
//!   F = -P A cos(theta) [ (1 - eps_s) e + 2 (eps_s cos(theta) + eps_d / 3) n ],
//! eps_s and eps_d the specular and diffuse reflectivities; drag on a plate is the flow's
//! momentum through its projected area A max(0, n.v_hat), along -v_hat (no lift). For a
//! convex body every plate facing the Sun or the flow is exposed (no self-shadowing).

use crate::error::{require_non_negative, require_positive, FfError, FfResult};
use crate::{Mat3, Vec3};

/// A flat plate fixed in the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plate {
    /// Outward unit normal in the body frame.
    pub normal_body: Vec3,
    pub area_m2: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub enum AreaModel {
    /// One area for every direction [m^2].
    Cannonball { area_m2: f64 },
    /// Plates of a convex body.
    FlatPlates { plates: Vec<Plate> },
}

/// Surface coefficients of drag and radiation pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceCoefficients {
    /// Drag coefficient C_D [-].
    pub drag_coefficient: f64,
    /// Cannonball radiation-pressure coefficient C_R (1 absorbing, 2 mirror) [-].
    pub reflectivity_coefficient: f64,
    /// Plate specular and diffuse reflectivities (eps_s + eps_d <= 1) [-].
    pub specular_reflectivity: f64,
    pub diffuse_reflectivity: f64,
}

impl SurfaceCoefficients {
    /// Coefficients of a cannonball: C_D and C_R, plates non-reflecting.
    pub fn cannonball(drag_coefficient: f64, reflectivity_coefficient: f64) -> Self {
        SurfaceCoefficients {
            drag_coefficient,
            reflectivity_coefficient,
            specular_reflectivity: 0.0,
            diffuse_reflectivity: 0.0,
        }
    }

    pub fn validate(&self) -> FfResult<()> {
        require_non_negative("drag_coefficient", self.drag_coefficient)?;
        if !(1.0..=2.0).contains(&self.reflectivity_coefficient) {
            return Err(FfError::invalid(
                "reflectivity_coefficient",
                self.reflectivity_coefficient,
                "must lie in [1, 2] (1 absorbing, 2 mirror)",
            ));
        }
        require_non_negative("specular_reflectivity", self.specular_reflectivity)?;
        require_non_negative("diffuse_reflectivity", self.diffuse_reflectivity)?;
        let sum = self.specular_reflectivity + self.diffuse_reflectivity;
        if sum > 1.0 {
            return Err(FfError::invalid(
                "specular_reflectivity + diffuse_reflectivity",
                sum,
                "must not exceed 1",
            ));
        }
        Ok(())
    }
}

impl AreaModel {
    /// The six facets of a cube of edge `edge_m` [m], faces normal to the body axes.
    pub fn cube(edge_m: f64) -> FfResult<Self> {
        require_positive("cube_edge_m", edge_m)?;
        let area_m2 = edge_m * edge_m;
        let mut plates = Vec::with_capacity(6);
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut normal_body = Vec3::zeros();
                normal_body[axis] = sign;
                plates.push(Plate {
                    normal_body,
                    area_m2,
                });
            }
        }
        Ok(AreaModel::FlatPlates { plates })
    }

    pub fn validate(&self) -> FfResult<()> {
        match self {
            AreaModel::Cannonball { area_m2 } => require_positive("area_m2", *area_m2).map(|_| ()),
            AreaModel::FlatPlates { plates } => {
                if plates.is_empty() {
                    return Err(FfError::invalid("plates", "none", "at least one plate"));
                }
                for p in plates {
                    require_positive("plate area_m2", p.area_m2)?;
                    if ((p.normal_body.norm() - 1.0).abs()) > 1e-9 {
                        return Err(FfError::invalid(
                            "plate normal_body",
                            format!("{:?}", p.normal_body.as_slice()),
                            "must be a unit vector",
                        ));
                    }
                }
                Ok(())
            }
        }
    }

    /// Area seen from the unit direction `dir_gcrf` [m^2] (attitude `body_from_gcrf`).
    pub fn projected_area_m2(&self, dir_gcrf: &Vec3, body_from_gcrf: &Mat3) -> f64 {
        match self {
            AreaModel::Cannonball { area_m2 } => *area_m2,
            AreaModel::FlatPlates { plates } => {
                let d = body_from_gcrf * dir_gcrf;
                plates
                    .iter()
                    .map(|p| p.area_m2 * p.normal_body.dot(&d).max(0.0))
                    .sum()
            }
        }
    }

    /// Radiation-pressure force per unit pressure [m^2] (force = pressure x this) for the
    /// unit Sun direction `to_sun_gcrf`, in GCRF.
    pub fn radiation_force_per_pressure(
        &self,
        to_sun_gcrf: &Vec3,
        body_from_gcrf: &Mat3,
        c: &SurfaceCoefficients,
    ) -> Vec3 {
        match self {
            AreaModel::Cannonball { area_m2 } => {
                -c.reflectivity_coefficient * area_m2 * to_sun_gcrf
            }
            AreaModel::FlatPlates { plates } => {
                let e_body = body_from_gcrf * to_sun_gcrf;
                let mut f_body = Vec3::zeros();
                for p in plates {
                    let cos_t = p.normal_body.dot(&e_body);
                    if cos_t > 0.0 {
                        f_body -= p.area_m2
                            * cos_t
                            * ((1.0 - c.specular_reflectivity) * e_body
                                + 2.0
                                    * (c.specular_reflectivity * cos_t
                                        + c.diffuse_reflectivity / 3.0)
                                    * p.normal_body);
                    }
                }
                body_from_gcrf.transpose() * f_body
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn absorbing() -> SurfaceCoefficients {
        SurfaceCoefficients::cannonball(2.2, 1.0)
    }

    #[test]
    fn cube_projected_area_is_the_sum_of_direction_cosines() {
        // A convex cube seen along unit d shows edge^2 (|d_x| + |d_y| + |d_z|).
        let cube = AreaModel::cube(0.2).unwrap();
        let att = Mat3::identity();
        for d in [
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 1.0).normalize(),
            Vec3::new(-0.3, 0.8, -0.52).normalize(),
        ] {
            let exact = 0.04 * (d.x.abs() + d.y.abs() + d.z.abs());
            assert!((cube.projected_area_m2(&d, &att) - exact).abs() < 1e-15);
        }
        // Face-on 0.04 m^2, corner-on sqrt(3) x 0.04 m^2.
        let diag = Vec3::new(1.0, 1.0, 1.0).normalize();
        assert!((cube.projected_area_m2(&diag, &att) - 0.04 * 3f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn absorbing_plates_push_along_minus_sun_with_projected_area() {
        // An absorbing convex body takes the photons' momentum through its shadow area.
        let cube = AreaModel::cube(0.2).unwrap();
        let att = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
        let e = Vec3::new(0.2, -0.9, 0.4).normalize();
        let f = cube.radiation_force_per_pressure(&e, &att, &absorbing());
        let expect = -cube.projected_area_m2(&e, &att) * e;
        assert!((f - expect).norm() < 1e-15, "{f} vs {expect}");
    }

    #[test]
    fn mirror_plate_face_on_doubles_the_force() {
        let plate = AreaModel::FlatPlates {
            plates: vec![Plate {
                normal_body: Vec3::x(),
                area_m2: 1.0,
            }],
        };
        let c = SurfaceCoefficients {
            specular_reflectivity: 1.0,
            ..absorbing()
        };
        let f = plate.radiation_force_per_pressure(&Vec3::x(), &Mat3::identity(), &c);
        assert!((f + 2.0 * Vec3::x()).norm() < 1e-15);
        // Lit from behind: no force.
        let back = plate.radiation_force_per_pressure(&-Vec3::x(), &Mat3::identity(), &c);
        assert_eq!(back, Vec3::zeros());
    }

    #[test]
    fn bad_surfaces_are_refused_by_name() {
        assert!(AreaModel::cube(0.0)
            .unwrap_err()
            .to_string()
            .contains("cube_edge_m"));
        let c = SurfaceCoefficients {
            reflectivity_coefficient: 2.5,
            ..absorbing()
        };
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("reflectivity_coefficient"));
        let c = SurfaceCoefficients {
            specular_reflectivity: 0.7,
            diffuse_reflectivity: 0.5,
            ..absorbing()
        };
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("must not exceed 1"));
    }
}
