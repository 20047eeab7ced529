//! What the engine makes of a scenario, built once: every value the run uses, resolved. The
//! file layer ([`crate::scenario`]) parses and range-checks; a plan validates that once and then
//! applies the engine's rules:
//! - modelling rules: the chief flies the deputies' mean ballistic coefficient unless
//!   `[drag.chief]` says otherwise (Morgan et al., Section V.A), the deputies' drag properties
//!   are drawn (a heterogeneous swarm) once;
//! - numerical choices: the chief's tolerance, the largest step, the fixed step of RK4, the
//!   Adams steps per sample from the stability limit at the perigee rate, the output windows.
//!
//! [`RunPlan`] is a `run` (a deployed swarm), [`PropagatePlan`] a `propagate` (given deputies);
//! [`SweepPlan`] a sweep (a run plan per point); `run` and `propagate`
//! share [`SharedPlan`] (chief, dynamics, settings, sample times), which `track` builds
//! from the same tables too.

mod propagate;
mod resources;
mod run;
mod shared;
mod sweep;

pub use propagate::{PropagatePlan, PropagateReport};
pub use resources::MemoryEstimate;
pub use run::{ReburnPlan, RunPlan};
pub use shared::{window_samples, SharedPlan, DEFAULT_CHIEF_TOL};
pub use sweep::{SweepPlan, MAX_SWEEP_PLAN_BYTES};
