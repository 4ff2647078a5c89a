//! Controllers: LQR state feedback.

pub mod lqr;

pub use lqr::Lqr;
