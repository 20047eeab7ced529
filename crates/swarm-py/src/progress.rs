//! Progress of a long call reported to a Python callback: the work (without the GIL) stores the
//! fraction done in an atomic, and the waiting thread (with the GIL, every 20 ms, see
//! [`crate::gil::detached_reporting`]) calls `progress(orbits_done, orbits_total)` when it
//! has moved.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// The fraction done of a call over `orbits` orbits, and the callback that hears of it.
pub struct OrbitProgress {
    fraction_bits: AtomicU64,
    orbits: f64,
    callback: Option<Py<PyAny>>,
    /// The fraction last reported, as f64 bits (NaN: none yet).
    reported_bits: AtomicU64,
}

impl OrbitProgress {
    /// Progress over `orbits` orbits, reported to `callback` (if any).
    pub fn new(orbits: f64, callback: Option<Py<PyAny>>) -> Self {
        OrbitProgress {
            fraction_bits: AtomicU64::new(0f64.to_bits()),
            orbits,
            callback,
            reported_bits: AtomicU64::new(f64::NAN.to_bits()),
        }
    }

    /// The work's side: the fraction done (0..1). Lock-free; callable from any thread.
    pub fn store(&self, fraction: f64) {
        self.fraction_bits
            .store(fraction.to_bits(), Ordering::Relaxed);
    }

    /// The waiting thread's side: calls the callback if the fraction moved since the last call.
    ///
    /// # Errors
    /// What the callback raised.
    pub fn tick(&self, py: Python<'_>) -> PyResult<()> {
        let Some(callback) = &self.callback else {
            return Ok(());
        };
        let bits = self.fraction_bits.load(Ordering::Relaxed);
        if bits != self.reported_bits.swap(bits, Ordering::Relaxed) {
            let f = f64::from_bits(bits);
            callback.call1(py, (f * self.orbits, self.orbits))?;
        }
        Ok(())
    }
}
