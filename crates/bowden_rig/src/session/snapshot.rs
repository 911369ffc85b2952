//! What a session reports to the UI that renders it: its state, the calls
//! it takes now, how its last run stopped and its counts. The page renders
//! this and decides nothing.

use super::jog::JogReport;
use super::state::{SessionState, StopReason};

/// What kind of stop a [`StopReason`] is, for a UI to render without
/// reading its text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StopKind {
    /// The experiment ran its duration.
    Finished,
    /// The user asked (`stop()`).
    Request,
    /// The port went away (`disconnect()`): the adapter must be connected
    /// again before anything else.
    Disconnect,
    /// A safety stop: a limit, the watchdog, a motor or adapter error, a
    /// refused pre-flight.
    Fault,
}

impl StopKind {
    /// `finished`, `request`, `disconnect` or `fault`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Finished => "finished",
            Self::Request => "request",
            Self::Disconnect => "disconnect",
            Self::Fault => "fault",
        }
    }
}

impl StopReason {
    /// Its kind.
    pub fn kind(&self) -> StopKind {
        match self {
            Self::Completed => StopKind::Finished,
            Self::Requested => StopKind::Request,
            Self::Disconnected => StopKind::Disconnect,
            _ => StopKind::Fault,
        }
    }
}

/// The calls a session takes now; any other is refused.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Actions {
    /// `connect()`: open the adapter.
    pub connect: bool,
    /// `arm()`: from Connected, or from Idle after a run that did not end
    /// in a disconnect (arming opens the adapter again first).
    pub arm: bool,
    /// `start()`: run the experiment.
    pub start: bool,
    /// `start_jog()`: run with a live target instead.
    pub jog: bool,
    /// `set_jog_target()` and `step_jog_target()`: jogging now.
    pub target: bool,
    /// `stop()`: motor off.
    pub stop: bool,
}

/// Counts since the session was made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Control periods ticked.
    pub periods: u64,
    /// Frames sent to the bus.
    pub frames_sent: u64,
    /// Frames received from the bus.
    pub frames_received: usize,
    /// Valid replies from our motor.
    pub replies: usize,
    /// Bytes skipped as garbage.
    pub garbage_bytes: usize,
    /// Error replies from the adapter.
    pub adapter_errors: usize,
    /// Frames that were not ours.
    pub ignored_frames: usize,
    /// Periods commanded late: their fresh read was not answered in time.
    pub late_reads: usize,
}

/// A session's report. See the [module docs](self).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot {
    /// Where it is.
    pub state: SessionState,
    /// What it takes now.
    pub actions: Actions,
    /// How the last run stopped, until the next `connect()`.
    pub stop: Option<StopReason>,
    /// The jog in progress: its target, its reference and the range.
    pub jog: Option<JogReport>,
    /// Its counts.
    pub counts: Counts,
}

impl Actions {
    /// What a session in `state`, last stopped for `stop`, takes (`target`
    /// also needs a jog in progress: [`RigSession::actions`](crate::RigSession::actions)
    /// knows; this says false).
    pub fn of(state: SessionState, stop: Option<StopReason>) -> Self {
        let rearm = stop.is_some_and(|r| r.kind() != StopKind::Disconnect);
        Self {
            connect: state == SessionState::Idle,
            arm: state == SessionState::Connected || (state == SessionState::Idle && rearm),
            start: state == SessionState::Armed,
            jog: state == SessionState::Armed,
            target: false,
            stop: state != SessionState::Idle,
        }
    }
}
