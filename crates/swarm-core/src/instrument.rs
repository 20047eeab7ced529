//! Process-wide counts of the engine's once-per-run steps, so that a test can check that a
//! front end validates a scenario once and draws the deputies' drag properties once. The
//! counters are relaxed atomics: two increments per run, nothing in any loop.

use std::sync::atomic::{AtomicUsize, Ordering};

static VALIDATIONS: AtomicUsize = AtomicUsize::new(0);
static DRAG_DRAWS: AtomicUsize = AtomicUsize::new(0);

pub(crate) fn count_validation() {
    VALIDATIONS.fetch_add(1, Ordering::Relaxed);
}

pub(crate) fn count_drag_draw() {
    DRAG_DRAWS.fetch_add(1, Ordering::Relaxed);
}

/// Validations of a `run`/`propagate` scenario ([`crate::scenario::Scenario::validate`]) so
/// far in this process.
pub fn validations() -> usize {
    VALIDATIONS.load(Ordering::Relaxed)
}

/// Times the deputies' drag properties of a deployed swarm were drawn
/// ([`crate::plan::RunPlan::new`]) so far in this process.
pub fn drag_draws() -> usize {
    DRAG_DRAWS.load(Ordering::Relaxed)
}
