//! Force models: point-mass and zonal gravity, exponential-atmosphere drag, thrust input.

pub mod drag;
pub mod force_model;
pub mod gravity;
pub mod gravity_field;

pub use drag::{Atmosphere, Drag};
pub use force_model::{ForceModel, ForceRhs};
pub use gravity::Gravity;
pub use gravity_field::GravityField;
