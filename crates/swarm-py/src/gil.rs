//! Running Rust work without the GIL, interruptible by Ctrl-C, with panics turned into Python
//! exceptions.

use crate::errors::swarm_error;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Runs `work` on a worker thread with the GIL released. The calling thread checks for signals
/// every 20 ms; on Ctrl-C it sets the flag `work` receives (which should stop the work at its
/// next check), waits for the worker, and raises the signal's exception. A panic in `work`
/// becomes `swarmrs.errors.SwarmError` instead of crossing into Python.
pub fn detached<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let outcome: Result<std::thread::Result<T>, PyErr> = py.detach(|| {
        std::thread::scope(|s| {
            let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
            let cancel_ref = &cancel;
            let handle = s.spawn(move || {
                let r = catch_unwind(AssertUnwindSafe(|| work(cancel_ref)));
                // Wake the waiting thread at once rather than at its next poll.
                let _ = done_tx.send(());
                r
            });
            let mut interrupt: Option<PyErr> = None;
            loop {
                match done_rx.recv_timeout(Duration::from_millis(20)) {
                    Ok(()) | Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
                }
                if interrupt.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        cancel.store(true, Ordering::SeqCst);
                        interrupt = Some(e);
                    }
                }
            }
            let joined = handle.join().unwrap_or_else(Err);
            match interrupt {
                Some(e) => Err(e),
                None => Ok(joined),
            }
        })
    });
    match outcome {
        Err(e) => Err(e),
        Ok(Ok(value)) => Ok(value),
        Ok(Err(panic)) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            Err(swarm_error(
                py,
                "SwarmError",
                format!("internal error (please report): {what}"),
            ))
        }
    }
}

/// Runs short `work` with the GIL released, with panics turned into `SwarmError`.
pub fn quick<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    match py.detach(|| catch_unwind(AssertUnwindSafe(work))) {
        Ok(v) => Ok(v),
        Err(_) => Err(swarm_error(
            py,
            "SwarmError",
            "internal error (please report)".into(),
        )),
    }
}
