//! Shared pieces of the benchmarks.

pub mod yardstick;
