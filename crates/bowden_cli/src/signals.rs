//! Ctrl-C, SIGTERM and SIGHUP as a flag that a loop polls once per turn, so
//! the loop (not a signal handler) decides what a clean stop sends.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Set once the process was asked to stop.
#[derive(Clone, Debug)]
pub struct Interrupt(Arc<AtomicBool>);

impl Interrupt {
    /// Installs the handler. A process can do this once.
    pub fn install() -> Result<Self, String> {
        let flag = Arc::new(AtomicBool::new(false));
        let set = Arc::clone(&flag);
        ctrlc::set_handler(move || set.store(true, Ordering::SeqCst))
            .map_err(|e| format!("cannot handle Ctrl-C: {e}"))?;
        Ok(Self(flag))
    }

    /// True once Ctrl-C (or SIGTERM, SIGHUP) arrived.
    pub fn is_set(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}
