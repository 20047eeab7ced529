//! SIGINT, SIGTERM and SIGHUP: the first one asks the running command to stop at its next
//! progress check (a window of samples, a sweep point's window, a formation update, a
//! tracking flight), so it ends its manifest and says where the partial results are; a second
//! one ends the process at once (exit 130, what a kill leaves: the manifest says `running`).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

/// Set by the first signal.
static STOP: AtomicBool = AtomicBool::new(false);
static INSTALL: Once = Once::new();

/// Installs the handler (once per process; later calls do nothing). Where no handler can be
/// installed the signals keep their default action (the process ends, as with SIGKILL).
pub fn install() {
    INSTALL.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if STOP.swap(true, Ordering::SeqCst) {
                eprintln!("\nstopping now");
                std::process::exit(130);
            }
            eprintln!("\nstopping at the next check (a second signal stops at once)");
        });
    });
}

/// True once a signal asked the command to stop.
pub fn requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

/// The flag itself, for the sweep's workers.
pub fn flag() -> &'static AtomicBool {
    &STOP
}
