//! Running Rust work without the GIL, interruptible by Ctrl-C, with panics turned into Python
//! exceptions.

use crate::errors::swarm_error;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

/// The engine's thread pool of this process, with the process id it was built in.
static POOL: Mutex<Option<(u32, Arc<rayon::ThreadPool>)>> = Mutex::new(None);

/// The thread pool the bindings run the engine on. It is built per process: a child forked
/// from a process that used swarmrs (a `ProcessPoolExecutor` with the `fork` start method)
/// inherits the parent's pool without its threads, so the child builds its own instead of
/// waiting on threads that do not exist. A pool whose thread stacks cannot fit under the
/// address-space limit is not started (the C library aborts a process whose new thread finds
/// no memory); the error says why no pool could be built.
pub fn pool() -> Result<Arc<rayon::ThreadPool>, String> {
    let pid = std::process::id();
    let mut slot = POOL.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some((owner, p)) = slot.as_ref() {
        if *owner == pid {
            return Ok(p.clone());
        }
    }
    swarm_results::limits::check_thread_room()?;
    let p = rayon::ThreadPoolBuilder::new()
        .build()
        .map_err(|e| swarm_results::limits::threads_not_started(&e))?;
    let p = Arc::new(p);
    *slot = Some((pid, p.clone()));
    Ok(p)
}

/// Runs `work` on this process's [`pool`] (on the calling thread's pool if none can be built).
fn on_pool<T: Send>(work: impl FnOnce() -> T + Send) -> T {
    match pool() {
        Ok(p) => p.install(work),
        Err(_) => work(),
    }
}

/// Runs `work` on a worker thread with the GIL released. The calling thread checks for signals
/// every 20 ms; on Ctrl-C it sets the flag `work` receives (which should stop the work at its
/// next check), waits for the worker, and raises the signal's exception. The work runs on
/// this process's [`pool`]. A panic in `work`
/// becomes `swarmrs.errors.SwarmError` instead of crossing into Python.
pub fn detached<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send,
) -> PyResult<T> {
    detached_reporting(py, work, &mut |_| Ok(()))
}

/// As [`detached`], and the waiting thread calls `tick` with the GIL at every check (every
/// 20 ms) and once when the work is done: the place to report progress to Python while the
/// work runs without the GIL. An error from `tick` stops the work like Ctrl-C and is raised.
pub fn detached_reporting<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send,
    tick: &mut (dyn FnMut(Python<'_>) -> PyResult<()> + Send),
) -> PyResult<T> {
    if let Err(message) = pool() {
        return Err(swarm_error(py, "SwarmError", message));
    }
    let cancel = AtomicBool::new(false);
    let outcome: Result<std::thread::Result<T>, PyErr> = py.detach(|| {
        std::thread::scope(|s| {
            let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
            let cancel_ref = &cancel;
            let spawned = std::thread::Builder::new().spawn_scoped(s, move || {
                let r = catch_unwind(AssertUnwindSafe(|| on_pool(|| work(cancel_ref))));
                // Wake the waiting thread at once rather than at its next poll.
                let _ = done_tx.send(());
                r
            });
            // No thread could be created (a process or memory limit): an error, not a panic.
            let handle = match spawned {
                Ok(h) => h,
                Err(e) => {
                    let message = format!("cannot start a worker thread: {e}");
                    return Err(Python::attach(|py| swarm_error(py, "SwarmError", message)));
                }
            };
            let mut interrupt: Option<PyErr> = None;
            loop {
                let finished = match done_rx.recv_timeout(Duration::from_millis(20)) {
                    Ok(()) | Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => true,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => false,
                };
                if interrupt.is_none() {
                    let checked = Python::attach(|py| {
                        if finished {
                            tick(py)
                        } else {
                            py.check_signals().and_then(|()| tick(py))
                        }
                    });
                    if let Err(e) = checked {
                        cancel.store(true, Ordering::SeqCst);
                        interrupt = Some(e);
                    }
                }
                if finished {
                    break;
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
    if let Err(message) = pool() {
        return Err(swarm_error(py, "SwarmError", message));
    }
    match py.detach(|| catch_unwind(AssertUnwindSafe(|| on_pool(work)))) {
        Ok(v) => Ok(v),
        Err(_) => Err(swarm_error(
            py,
            "SwarmError",
            "internal error (please report)".into(),
        )),
    }
}
