//! Long Rust calls made from Python: run without the GIL on a worker thread while the calling
//! thread watches for Ctrl-C (`check_signals`), and stop at the next progress point when it
//! comes.

use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors::KheperaError;

/// The unwinding payload that stops cancelled work (raised without the panic hook, so nothing
/// is printed).
struct Cancelled;

/// How often the calling thread looks for a pending signal.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// Runs `work` with the GIL released. `work` gets a progress callback to call between chunks of
/// work (e.g. each learning move): after Ctrl-C it unwinds out of `work`, and the signal's
/// exception (`KeyboardInterrupt`) is raised.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&(dyn Fn() + Sync)) -> T + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let progress = || {
        if cancel.load(Ordering::Relaxed) {
            resume_unwind(Box::new(Cancelled));
        }
    };
    let mut signal: Option<PyErr> = None;
    let outcome = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel();
            let progress = &progress;
            scope.spawn(move || {
                let outcome = catch_unwind(AssertUnwindSafe(|| work(progress)));
                // The receiver lives until this thread is joined.
                let _ = tx.send(outcome);
            });
            loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(outcome) => break outcome,
                    Err(mpsc::RecvTimeoutError::Timeout) => {
                        if signal.is_none()
                            && let Err(e) = Python::attach(|py| py.check_signals())
                        {
                            signal = Some(e);
                            cancel.store(true, Ordering::Relaxed);
                        }
                    }
                    Err(mpsc::RecvTimeoutError::Disconnected) => {
                        unreachable!("the worker always sends its outcome")
                    }
                }
            }
        })
    });
    match (outcome, signal) {
        (_, Some(e)) => Err(e),
        (Ok(value), None) => Ok(value),
        (Err(payload), None) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_owned());
            Err(KheperaError::new_err(format!(
                "internal error in the Rust core: {message}"
            )))
        }
    }
}
