//! `swarmrs._swarmrs`: the native half of the Python package. Bindings only convert between
//! numpy arrays / Python objects and `swarm-core`; the physics, the numbers and the errors are
//! swarm-core's. The pure-Python package `swarmrs` (python/swarmrs) wraps these functions with
//! argument normalisation, docstrings, typing and plots.

use pyo3::prelude::*;

mod arrays;
mod errors;
mod export;
mod formation;
mod frames;
mod gil;
mod guidance;
mod metrics;
mod progress;
mod runs;
mod scenario;
mod sweeps;
mod tracking;

/// The extension's own allocations go to mimalloc, not the host process's malloc: a Dask
/// worker sets `MALLOC_TRIM_THRESHOLD_=65536`, which fixes glibc's mmap threshold and makes
/// every large buffer of a run a fresh mapping (10x the page faults; docs/BENCHMARKS.md
/// section 12). Python's and numpy's allocations are unaffected.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The native module.
#[pymodule]
fn _swarmrs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // The output tables' columns, from the core (the CLI writes the same headers).
    use swarm_core::experiment::SWEEP_METRICS;
    use swarm_core::tracking::columns::{CASES_COLUMNS, HISTORY_COLUMNS};
    m.add("SWEEP_METRICS", SWEEP_METRICS.to_vec())?;
    m.add("CASES_COLUMNS", CASES_COLUMNS.to_vec())?;
    m.add("HISTORY_COLUMNS", HISTORY_COLUMNS.to_vec())?;
    m.add(
        "ERROR_CLASSES",
        swarm_core::error::ErrorKind::ALL
            .iter()
            .filter_map(|k| errors::class_of(*k).map(|c| (k.name(), c)))
            .collect::<Vec<_>>(),
    )?;
    m.add_class::<scenario::NativeScenario>()?;
    m.add_class::<sweeps::NativeSweep>()?;
    m.add_function(wrap_pyfunction!(sweeps::sweep_point, m)?)?;
    m.add_function(wrap_pyfunction!(runs::run, m)?)?;
    m.add_function(wrap_pyfunction!(runs::propagate, m)?)?;
    m.add_function(wrap_pyfunction!(export::write_oem, m)?)?;
    m.add_function(wrap_pyfunction!(export::iso_utc, m)?)?;
    m.add_function(wrap_pyfunction!(export::write_czml, m)?)?;
    m.add_class::<formation::NativeFormationScenario>()?;
    m.add_function(wrap_pyfunction!(formation::run_formation, m)?)?;
    m.add_class::<tracking::NativeTrackingScenario>()?;
    m.add_function(wrap_pyfunction!(tracking::run_tracking, m)?)?;
    m.add_function(wrap_pyfunction!(frames::classical_to_eci, m)?)?;
    m.add_function(wrap_pyfunction!(frames::eci_to_classical, m)?)?;
    m.add_function(wrap_pyfunction!(frames::eci_to_hybrid, m)?)?;
    m.add_function(wrap_pyfunction!(frames::hybrid_to_eci, m)?)?;
    m.add_function(wrap_pyfunction!(frames::eci_to_lvlh, m)?)?;
    m.add_function(wrap_pyfunction!(frames::lvlh_to_eci, m)?)?;
    m.add_function(wrap_pyfunction!(guidance::burn, m)?)?;
    m.add_function(wrap_pyfunction!(guidance::law_names, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::drift, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::collisions, m)?)?;
    Ok(())
}
