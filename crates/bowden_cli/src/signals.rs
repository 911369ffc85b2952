//! Ctrl-C, SIGTERM and SIGHUP as a value that a loop polls once per turn,
//! so the loop (not a signal handler) decides what a clean stop sends, and
//! the exit code can say which signal it was (128 + its number, as shells
//! report a process a signal ended: 130, 143, 129).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use signal_hook::consts::{SIGINT, SIGTERM};

/// The signals that ask for a clean stop.
#[cfg(unix)]
const SIGNALS: [i32; 3] = [SIGINT, SIGTERM, signal_hook::consts::SIGHUP];
#[cfg(not(unix))]
const SIGNALS: [i32; 2] = [SIGINT, SIGTERM];

/// Holds the last stop signal that arrived, 0 for none.
#[derive(Clone, Debug)]
pub struct Interrupt(Arc<AtomicUsize>);

impl Interrupt {
    /// Installs the handlers (signal-hook's, which only store the number).
    pub fn install() -> Result<Self, String> {
        let last = Arc::new(AtomicUsize::new(0));
        for signal in SIGNALS {
            let number = usize::try_from(signal).unwrap_or(0);
            signal_hook::flag::register_usize(signal, Arc::clone(&last), number)
                .map_err(|e| format!("cannot handle signal {signal}: {e}"))?;
        }
        Ok(Self(last))
    }

    /// True once Ctrl-C (or SIGTERM, SIGHUP) arrived.
    pub fn is_set(&self) -> bool {
        self.signal().is_some()
    }

    /// The signal that arrived last, if any.
    pub fn signal(&self) -> Option<i32> {
        match self.0.load(Ordering::SeqCst) {
            0 => None,
            n => i32::try_from(n).ok(),
        }
    }

    /// The exit code for a stop on this signal: 128 + its number, within a
    /// byte (SIGINT 130, SIGTERM 143, SIGHUP 129).
    pub fn exit_code(&self) -> Option<u8> {
        self.signal().and_then(|s| u8::try_from(128 + s).ok())
    }
}
