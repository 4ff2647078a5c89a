//! Resource limits of one run (docs/models/resource_limits.md).
//!
//! A buffer whose length the user chooses (a history, an output grid) is checked against
//! [`MAX_BUFFER_BYTES`] before the run starts and then allocated fallibly, and a run is
//! refused above [`MAX_STEPS`] integration steps, so that a too-long or too-fine run is a
//! typed error naming the setting instead of an allocation abort or an endless loop.

use crate::error::{FfError, FfResult};
use std::fmt::Display;

/// Largest buffer one run may hold [bytes] (1 GiB): the history and its copy on the way
/// to Python and Parquet then stay within a 4 GiB address space.
pub const MAX_BUFFER_BYTES: u64 = 1 << 30;

/// Most integration steps of one run [-]: 1e9 steps is ~30 years at a 1 s step, and hours
/// of computing; more is a mistyped step or duration, not a plan.
pub const MAX_STEPS: f64 = 1e9;

fn human_bytes(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.2} GB", b / 1e9)
    } else {
        format!("{:.2} MB", b / 1e6)
    }
}

/// Refuse `steps` above [`MAX_STEPS`]; `field`/`value` name the setting that chose them.
pub fn check_steps(field: &str, value: impl Display, steps: f64) -> FfResult<()> {
    if steps.is_finite() && steps <= MAX_STEPS {
        return Ok(());
    }
    Err(FfError::invalid(
        field,
        value,
        &format!(
            "at most {MAX_STEPS:.0e} integration steps per run (this needs {steps:.3e}); \
             shorten the run or lengthen the step"
        ),
    ))
}

/// Refuse `rows` rows of `row_bytes` bytes above [`MAX_BUFFER_BYTES`]; returns the row count.
pub fn check_rows(
    field: &str,
    value: impl Display,
    rows: f64,
    row_bytes: usize,
) -> FfResult<usize> {
    let bytes = rows * row_bytes as f64;
    if rows.is_finite() && rows >= 0.0 && bytes <= MAX_BUFFER_BYTES as f64 {
        return Ok(rows as usize);
    }
    Err(FfError::invalid(
        field,
        value,
        &format!(
            "a run whose records fit in {} (this needs {:.0} rows of {row_bytes} B = {}); \
             shorten the run or record less often",
            human_bytes(MAX_BUFFER_BYTES as f64),
            rows,
            human_bytes(bytes)
        ),
    ))
}

/// An empty vector with room for `n` items, or a typed error if the memory is not there.
pub fn try_vec<T>(field: &str, value: impl Display, n: usize) -> FfResult<Vec<T>> {
    let mut v = Vec::new();
    reserve(&mut v, field, value, n)?;
    Ok(v)
}

/// Reserve room for `extra` more items in `v`, or a typed error if the memory is not there.
pub fn reserve<T>(v: &mut Vec<T>, field: &str, value: impl Display, extra: usize) -> FfResult<()> {
    v.try_reserve_exact(extra).map_err(|_| {
        FfError::invalid(
            field,
            value,
            &format!(
                "a run whose records fit in the memory available ({} more needed)",
                human_bytes((extra * std::mem::size_of::<T>()) as f64)
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_at_the_limit_pass_and_one_more_is_refused() {
        let row = 56usize;
        let fit = (MAX_BUFFER_BYTES / row as u64) as f64;
        assert_eq!(check_rows("duration", 1.0, fit, row).unwrap(), fit as usize);
        let e = check_rows("duration", 1.0, fit + 1.0, row).unwrap_err();
        assert!(e.to_string().starts_with("duration = 1: "), "{e}");
        assert!(check_rows("duration", 1.0, f64::INFINITY, row).is_err());
    }

    #[test]
    fn steps_above_the_limit_name_the_field() {
        assert!(check_steps("step_s", 1.0, MAX_STEPS).is_ok());
        let e = check_steps("step_s", 1e-6, 2.9e11).unwrap_err();
        assert!(e.to_string().starts_with("step_s = 0.000001: "), "{e}");
        assert!(check_steps("step_s", 1.0, f64::NAN).is_err());
    }

    #[test]
    fn an_impossible_reservation_is_an_error_not_an_abort() {
        // usize::MAX / 8 items of 8 bytes overflow the address space: try_reserve says so.
        let e = try_vec::<f64>("orbits", 100000, usize::MAX / 8).unwrap_err();
        assert!(e.to_string().starts_with("orbits = 100000: "), "{e}");
        let v = try_vec::<f64>("orbits", 1, 1000).unwrap();
        assert!(v.capacity() >= 1000);
    }
}
