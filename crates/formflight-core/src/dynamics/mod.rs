//! Force models: point-mass and zonal gravity (the onboard J2..J6 path), and the truth's
//! spherical-harmonic field, Sun and Moon, Harris-Priester drag and radiation pressure with
//! the conical Earth shadow; exponential-atmosphere drag; thrust input.

pub mod area_model;
pub mod drag;
pub mod force_model;
pub mod gravity;
pub mod gravity_field;
pub mod harris_priester;
pub mod shadow;
pub mod slow_forces;
pub mod third_body;
pub mod truth_forces;
pub mod truth_propagation;
pub mod uniform_rotation_environment;
#[cfg(test)]
pub(crate) mod validation_csv;

pub use area_model::{AreaModel, Plate, SurfaceCoefficients};
pub use drag::{Atmosphere, Drag};
pub use force_model::{ForceModel, ForceRhs};
pub use gravity::Gravity;
pub use gravity_field::GravityField;
pub use slow_forces::{SlowForceSampler, SlowSample};
pub use truth_forces::{
    DragModel, SpacecraftBody, StepSurface, TruthForceConfig, TruthForces, TruthRhs, TruthWorld,
};
pub use uniform_rotation_environment::UniformRotationEnvironment;
