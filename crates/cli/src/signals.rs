//! The signals that end a run of `khepera control`: Ctrl-C (SIGINT), a supervisor's or
//! `timeout`'s SIGTERM, and a closed terminal's SIGHUP. Each sets one stop flag, which the
//! control loop and the serial robot watch, and the run then ends the normal way: motors
//! stopped, recording finished, model saved, report printed, and an exit status of
//! 128 + the signal's number.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use anyhow::Context;
use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// The signals handled.
const HANDLED: [i32; 3] = [SIGINT, SIGTERM, SIGHUP];

/// The stop flag and the last signal that set it.
pub struct Signals {
    stop: Arc<AtomicBool>,
    last: Arc<AtomicUsize>,
}

impl Signals {
    /// Replaces the default action of SIGINT, SIGTERM and SIGHUP (ending the process at once)
    /// with setting the stop flag.
    pub fn install() -> anyhow::Result<Self> {
        let stop = Arc::new(AtomicBool::new(false));
        let last = Arc::new(AtomicUsize::new(0));
        for signal in HANDLED {
            // The number first, so that whoever sees the flag set also sees which signal.
            signal_hook::flag::register_usize(signal, Arc::clone(&last), signal as usize)
                .and_then(|_| signal_hook::flag::register(signal, Arc::clone(&stop)))
                .with_context(|| format!("cannot handle {}", name(signal)))?;
        }
        Ok(Self { stop, last })
    }

    /// The flag every handled signal sets.
    pub fn flag(&self) -> &Arc<AtomicBool> {
        &self.stop
    }

    /// The signal that stopped the run, if one did.
    pub fn received(&self) -> Option<Signal> {
        match self.last.load(Ordering::SeqCst) {
            0 => None,
            n => Some(Signal(n as i32)),
        }
    }
}

/// A signal that ended a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signal(pub i32);

impl Signal {
    /// Its conventional name.
    pub fn name(self) -> &'static str {
        name(self.0)
    }

    /// What sends it, for the closing line.
    pub fn describe(self) -> String {
        match self.0 {
            SIGINT => "Ctrl-C (SIGINT)".to_owned(),
            SIGHUP => "SIGHUP (the terminal closed)".to_owned(),
            n => name(n).to_owned(),
        }
    }

    /// The shell's exit status for a process ended by it: 128 + its number.
    pub fn exit_status(self) -> u8 {
        u8::try_from(128 + self.0).unwrap_or(u8::MAX)
    }
}

fn name(signal: i32) -> &'static str {
    match signal {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        SIGHUP => "SIGHUP",
        _ => "a signal",
    }
}

/// The error of a run a signal ended: `main` exits with [`Signal::exit_status`].
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct Interrupted {
    /// The signal.
    pub signal: Signal,
    /// The closing line.
    pub message: String,
}
