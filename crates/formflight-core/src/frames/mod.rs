//! Reference frames: ECI and the chief-centred Hill frame.

pub mod hill;
pub mod hill_perturbed;

pub use hill::{
    eci_from_hill, eci_state_from_rel_hill, hill_angular_velocity, hill_from_eci, rel_state_hill,
    validate_chief, RelState,
};
