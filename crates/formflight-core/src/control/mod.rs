//! Controllers: LQR state feedback and its saturation by the PWM authority.

pub mod lqr;
pub mod saturation;

pub use lqr::Lqr;
