//! The real world's environment: time scales, Earth orientation (IAU 2006/2000A with IERS
//! EOP), the Sun and Moon, and the cached provider that serves them to the force models.

pub mod config;
pub mod earth_orientation;
pub mod eop;
pub mod ephemerides;
pub mod provider;
pub mod time_scales;

pub use config::EnvironmentConfig;
pub use eop::{EopTable, EopValues};
pub use provider::RealWorldEnvironment;
pub use time_scales::{Instant, SimEpoch, TimeScaleName};
#[cfg(test)]
mod validation_erfa;
