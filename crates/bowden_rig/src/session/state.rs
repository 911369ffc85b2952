//! The session's states, why it stopped, and calls made in the wrong state.

use core::fmt;

use crate::gsusb::CanError;
use crate::lk::ErrorFlags;

/// Where a session is.
///
/// ```text
/// Idle --connect--> Connected --arm--> Arming --(run echo + state 2)--> Armed
///   ^                                                                     | start
///   +---- Stopping <--(stop, watchdog, limit, motor error, done)----- Running
/// ```
/// `disconnect()` goes straight to Idle from anywhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SessionState {
    /// The adapter is closed and the motor was last told off.
    Idle,
    /// The adapter is open; the motor has not been told to run.
    Connected,
    /// Run (0x88) sent; waiting for its echo and a state-2 reply, after the
    /// input-timeout pre-flight (see
    /// [`InputTimeoutCheck`](super::InputTimeoutCheck)).
    Arming,
    /// The motor runs with no torque command; state 2 (0x9C) is read every
    /// period to keep the feedback fresh.
    Armed,
    /// Every period sends a torque command (0xA1) from the control loop.
    Running,
    /// Motor off (0x80) sent; waiting for its echo, resending a few times.
    Stopping,
}

impl fmt::Display for SessionState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Idle => "idle",
            Self::Connected => "connected",
            Self::Arming => "arming",
            Self::Armed => "armed",
            Self::Running => "running",
            Self::Stopping => "stopping",
        })
    }
}

/// Why a session stopped. Every one of these sends motor off (0x80) and ends
/// Idle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopReason {
    /// `stop()` was called.
    Requested,
    /// The experiment's duration `dur_s` elapsed.
    Completed,
    /// `disconnect()` was called.
    Disconnected,
    /// A request went unanswered for the watchdog's time.
    Watchdog {
        /// The watchdog, ms.
        ms: f64,
    },
    /// No secondary-encoder frame for the watchdog's time.
    SecondaryWatchdog {
        /// The watchdog, ms.
        ms: f64,
    },
    /// The controller or the observer diverged: a command or the velocity
    /// estimate is not finite, or the estimate is far beyond any speed the
    /// rig allows.
    Diverged {
        /// The velocity estimate, rad/s (NaN or infinite if that diverged).
        vel_hat_rad_s: f64,
        /// The torque the controller asked for, N·m.
        tau_nm: f64,
    },
    /// The measured angle left the soft limits.
    AngleLimit {
        /// The angle, rad, relative to the angle at arming.
        theta_rad: f64,
    },
    /// The motor's speed exceeded the velocity limit.
    VelocityLimit {
        /// The output speed, rad/s.
        omega_rad_s: f64,
    },
    /// The motor reported error flags (0x9A).
    MotorError(ErrorFlags),
    /// The motor reported itself off (motorState 0x10) while armed.
    MotorReportedOff,
    /// The secondary-encoder node flagged its reading invalid.
    SecondaryFault,
    /// The adapter answered a command with an error (SLCAN BEL).
    AdapterError,
    /// The adapter refused to set the bitrate or to open.
    AdapterRefusedOpen,
    /// The adapter reported a CAN error (no acknowledgement, bus off, a
    /// protocol violation) or lost received frames, while armed.
    BusError(CanError),
    /// The USB link between the host and the adapter failed: a stalled
    /// endpoint or a transfer that did not complete in time.
    LinkFault(LinkFault),
    /// Arming's pre-flight: the motor did not flag an input-signal timeout
    /// when commands paused, so it would keep its last command if the host
    /// died. Arming is refused.
    NoInputTimeout {
        /// The pause, ms.
        pause_ms: f64,
    },
}

impl StopReason {
    /// True for the reasons that are faults rather than requests.
    pub fn is_fault(&self) -> bool {
        !matches!(self, Self::Requested | Self::Completed | Self::Disconnected)
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Requested => f.write_str("stopped on request"),
            Self::Completed => f.write_str("the experiment finished"),
            Self::Disconnected => f.write_str("disconnected"),
            Self::Watchdog { ms } => {
                write!(f, "watchdog: a request went {ms} ms without a valid motor reply")
            }
            Self::SecondaryWatchdog { ms } => {
                write!(f, "watchdog: no secondary-encoder frame for {ms} ms")
            }
            Self::Diverged {
                vel_hat_rad_s,
                tau_nm,
            } => write!(
                f,
                "the controller diverged (velocity estimate {:.1}°/s, torque asked {tau_nm:.3} N·m): check the gains (the gain check lists what fails)",
                bowden_core::math::rad_to_deg(vel_hat_rad_s)
            ),
            Self::AngleLimit { theta_rad } => write!(
                f,
                "angle limit: {:.1}° is outside the soft limits",
                bowden_core::math::rad_to_deg(theta_rad)
            ),
            Self::VelocityLimit { omega_rad_s } => write!(
                f,
                "velocity limit: {:.1}°/s is beyond the limit",
                bowden_core::math::rad_to_deg(omega_rad_s)
            ),
            Self::MotorError(flags) => write!(f, "motor error: {flags}"),
            Self::MotorReportedOff => f.write_str("the motor reported itself off"),
            Self::SecondaryFault => f.write_str("the secondary encoder reported a fault"),
            Self::AdapterError => f.write_str("the adapter answered with an error"),
            Self::AdapterRefusedOpen => f.write_str("the adapter refused to open the channel"),
            Self::BusError(e) => write!(f, "the adapter reported a CAN bus error: {e}"),
            Self::LinkFault(fault) => write!(f, "the USB link to the adapter failed: {fault}"),
            Self::NoInputTimeout { pause_ms } => write!(
                f,
                "pre-flight: the motor did not flag an input-signal timeout in a {pause_ms} ms pause of commands, so it would keep its last torque if this host died; enable its input-signal timeout (shorter than {pause_ms} ms) in the motor's configuration (docs/HARDWARE.md), or arm without the check"
            ),
        }
    }
}

/// A failure of a USB transfer that the host saw (the session cannot see
/// transfers: the host that moves them reports it with
/// [`RigSession::link_fault`](super::RigSession::link_fault)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkFault {
    /// An endpoint answered STALL; the host cleared the halt.
    Stalled {
        /// The endpoint's number.
        endpoint: u8,
        /// True for an IN endpoint.
        inbound: bool,
    },
    /// A transfer did not complete within its bound.
    TimedOut {
        /// The endpoint's number.
        endpoint: u8,
        /// True for an IN endpoint.
        inbound: bool,
        /// The bound, ms.
        ms: u32,
    },
    /// Every echo id is in flight: the adapter has taken this many frames
    /// and echoed none of them, so the bus is not taking them (the
    /// kernel's driver stops sending here too). Only motor off goes out
    /// after it.
    Backlog {
        /// The frames unechoed.
        frames: u32,
    },
}

impl fmt::Display for LinkFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let way = |inbound: bool| if inbound { "IN" } else { "OUT" };
        match *self {
            Self::Stalled { endpoint, inbound } => write!(
                f,
                "endpoint {endpoint} {} stalled (the halt was cleared)",
                way(inbound)
            ),
            Self::TimedOut {
                endpoint,
                inbound,
                ms,
            } => write!(
                f,
                "a transfer on endpoint {endpoint} {} did not complete in {ms} ms",
                way(inbound)
            ),
            Self::Backlog { frames } => write!(
                f,
                "the adapter has echoed none of the last {frames} frames sent: the bus is not taking them"
            ),
        }
    }
}

/// A call made in a state that does not allow it. Nothing changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SessionError {
    /// What was asked: `"connect"`, `"arm"`, `"start"`, `"jog"`, …
    pub action: &'static str,
    /// The state the session was in.
    pub state: SessionState,
}

impl fmt::Display for SessionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot {} while {}", self.action, self.state)
    }
}
