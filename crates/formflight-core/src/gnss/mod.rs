//! Receiver-level GNSS: the GPS constellation, antenna visibility, pseudorange and carrier-phase
//! observables with their error processes, and relative navigation from carrier phase.

pub mod constellation;
pub mod gauss_markov;
pub mod receiver;
pub mod relative_filter;
pub mod relative_study;
pub mod visibility;
