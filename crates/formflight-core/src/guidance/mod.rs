//! Guidance: the reference trajectory a controller tracks.

pub mod reference_tracker;

pub use reference_tracker::{ReferenceModel, ReferenceTracker};
