//! LQR state feedback u = -K (x - x_ref) on the Hill-frame relative state (eq. 21).
//!
//! The gain is designed once (Python solves the continuous algebraic Riccati equation
//! for the HCW error dynamics, eqs. 18-20) and handed to the core as a 3x6 matrix.

use crate::error::{require_finite, FfResult};
use crate::{State6, Vec3};
use nalgebra::SMatrix;

pub type Gain = SMatrix<f64, 3, 6>;

#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// Gain [1/s^2 on position, 1/s on velocity].
    pub k: Gain,
}

impl Lqr {
    /// Gain from 18 numbers in row-major order (3 rows of 6).
    pub fn from_row_major(k: &[f64]) -> FfResult<Self> {
        if k.len() != 18 {
            return Err(crate::FfError::invalid(
                "lqr_gain",
                format!("{} values", k.len()),
                "must have 18 values (3x6, row-major)",
            ));
        }
        require_finite("lqr_gain", k)?;
        Ok(Lqr {
            k: Gain::from_row_slice(k),
        })
    }

    /// Commanded acceleration in the Hill frame [m/s^2].
    #[inline]
    pub fn command(&self, x: &State6, x_ref: &State6) -> Vec3 {
        -(self.k * (x - x_ref))
    }
}
