//! The range checks every schema shares: a value is finite and in its allowed range, or the
//! error names the key and the allowed range.

use super::error::ScenarioError;

/// A number as a reader would write it: plain for ordinary magnitudes, scientific otherwise.
pub(crate) fn show(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

pub(crate) fn finite(key: &str, v: f64) -> Result<f64, ScenarioError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ScenarioError::new(
            key,
            format!("= {v} is not a finite number"),
        ))
    }
}

/// Checks that `v` is finite and `ok` holds; the error names `key` and the `allowed` range.
pub(crate) fn in_range(key: &str, v: f64, ok: bool, allowed: &str) -> Result<(), ScenarioError> {
    finite(key, v)?;
    if ok {
        Ok(())
    } else {
        Err(ScenarioError::new(
            key,
            format!("= {} is out of range (allowed: {allowed})", show(v)),
        ))
    }
}
