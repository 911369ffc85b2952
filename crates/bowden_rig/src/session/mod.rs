//! The 200 Hz rig loop, independent of transport and clock.
//!
//! A [`RigSession`] owns the adapter codec, the core's
//! [`ControlLoop`](bowden_core::control_loop::ControlLoop) and
//! [`Experiment`](bowden_core::experiment::Experiment), and the safety
//! logic. The caller moves bytes: it feeds what the serial port read to
//! [`RigSession::receive`], calls [`RigSession::tick`] once per control
//! period, and writes whatever [`RigSession::poll_output`] returns. Every
//! call takes the caller's time `now_secs`.
//!
//! How a period reads its angle is the rig table's `angle_read`
//! ([`AngleRead`]):
//! - **fresh** (the default): the period starts by reading state 2 (0x9C);
//!   its reply arrives in [`RigSession::receive`], which computes the
//!   command and queues the torque frame (0xA1) at once, so a host writes
//!   [`RigSession::poll_output`] after `receive` as well as after `tick`.
//!   The law sees the angle of its own sample, as the simulation does
//!   (`meas_delay=0`), late only by the read's round trip. A reply not back
//!   by [`RigSession::wake_deadline`] (half a period) is commanded on the
//!   latest angle there is, when the host calls [`RigSession::watch`] then,
//!   and counted in [`LinkStats::late_reads`].
//! - **reply**: each period sends one torque command and the motor answers
//!   it with its state at that moment; the next period's command is
//!   computed from that answer, so the loop runs on feedback one period old
//!   (`meas_delay=1` in the simulation's terms).
//!
//! Angles are zeroed at arming: the experiment's 60° step is relative to
//! where the arm rested.
//!
//! ## Safety
//! - Every command is clamped to the smallest of the configured limit, the
//!   scenario's `tau_max_nm` and the motor's peak (2.5 N·m), then rounded to
//!   iqControl and clamped to ±2048.
//! - Soft angle limits (on the measured angle and on the motor's) and a
//!   velocity limit, checked on every reply while armed or running: beyond
//!   either, stop.
//! - A watchdog in time: a request unanswered for `watchdog_ms` (15 ms),
//!   whatever the control period, stops. With a secondary encoder, the same
//!   for its frames.
//! - Divergence: a torque or velocity estimate that is not finite, or an
//!   estimate beyond ten times the velocity limit, stops within the period,
//!   before any command computed from it goes out.
//! - Error flags: state 1 (0x9A) is read every `state1_every` (20) periods;
//!   any flag set, or the motor reporting itself off, stops.
//! - An SLCAN error reply (BEL) while the motor is armed stops; so does a
//!   CAN error frame or an overflow from a gs_usb adapter, and a USB link
//!   fault the host reports ([`RigSession::link_fault`]).
//! - **Every exit** (`stop()`, `disconnect()`, a fault, the end of the run)
//!   sends motor off (0x80), closes the adapter and ends
//!   [`SessionState::Idle`], with a [`StopReason`]. `stop()` and faults pass
//!   through [`SessionState::Stopping`] until the motor echoes 0x80 (or
//!   `off_attempts` frames went unanswered); `disconnect()` is immediate.

mod config;
mod feedback;
mod frame_log;
mod jog;
mod options;
mod recording;
mod snapshot;
mod state;

pub use config::{
    AngleRead, ConfigError, FeedbackSource, InputTimeoutCheck, RigConfig, FRESH_WAIT_PERIODS,
    MAX_WATCHDOG_MS,
};
pub use feedback::{Feedback, LinkStats};
pub use frame_log::{Direction, FrameLog, LoggedFrame, FRAME_LOG_LEN};
pub use jog::{JogReport, JOG_MARGIN_RAD, JOG_MAX_S};
pub use options::{OptionsError, RigOptions, RigParamError, RigValue};
pub use recording::{
    csv_head, CsvError, Recording, RigSample, ANGLE_READ_COMMENT, CSV_HEADER, MAX_CSV_ROWS,
};
pub use snapshot::{Actions, Counts, Snapshot, StopKind};
pub use state::{LinkFault, SessionError, SessionState, StopReason};

use alloc::vec::Vec;
use core::f64::consts::PI;

use bowden_core::control_loop::ControlLoop;
use bowden_core::experiment::Experiment;
use bowden_core::{ExperimentKind, Scenario};
use jog::Jog;

use crate::adapter::{HostAdapter, LinkEvent};
use crate::frame::CanFrame;
use crate::lk::{
    EncoderUnwrapper, ErrorFlags, IqControl, LkCommand, LkReply, MotorState, State1, State2,
};
use crate::secondary_encoder::SecondaryEncoderFrame;

/// A velocity estimate beyond this many times the velocity limit is a
/// diverged observer: the rig stops at the limit itself, so no real motion
/// gets there.
pub const DIVERGED_SPEED_FACTOR: f64 = 10.0;

/// Zero-torque commands the input-timeout pre-flight sends before its pause.
pub const PREFLIGHT_HOLD_PERIODS: u32 = 3;

/// Where arming is (see [`InputTimeoutCheck`]).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Preflight {
    /// Flags cleared (0x9B) and run (0x88) sent: waiting for the clear, the
    /// run echo and a state 2.
    Clearing {
        /// The clear has been answered with no flag left.
        cleared: bool,
    },
    /// Holding zero torque (0xA1, iq 0) for this many more periods.
    Holding {
        /// Periods left.
        left: u32,
    },
    /// Sending nothing until then, so that the motor's timeout runs out.
    Pausing {
        /// The caller's time the pause ends.
        until: f64,
    },
    /// State 1 (0x9A) asked: its input-timeout flag decides.
    Reading,
    /// Proven, or skipped: run echo and state 2, then Armed.
    Ready,
}

/// A fresh read sent at a period's start: the period's command waits for
/// its reply (and, with a secondary encoder, for one of its frames after
/// it), until the deadline.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PendingRead {
    /// The period's start: its sample's time.
    period_secs: f64,
    /// When the command goes out on the latest angle if no reply has come.
    deadline_secs: f64,
    /// The motor's state 2 has come since the read went out.
    motor_in: bool,
    /// The secondary encoder's frame has come since (always true without
    /// one).
    secondary_in: bool,
}

impl PendingRead {
    fn complete(&self) -> bool {
        self.motor_in && self.secondary_in
    }
}

/// The latest motor reply, as received.
#[derive(Clone, Copy, Debug)]
struct MotorReading {
    state: State2,
    counts: i64,
    received_secs: f64,
}

/// Where a run's reference comes from.
#[derive(Clone, Debug)]
enum Source {
    /// The scenario's experiment, for its duration.
    Experiment(Experiment),
    /// The user's live target (`start_jog()`), until stopped.
    Jog(Jog),
}

/// The control loop of a run, from `start()` until it ends.
#[derive(Clone, Debug)]
struct Run {
    control: ControlLoop,
    source: Source,
    t0_secs: f64,
}

/// The rig loop: state machine, safety and recording. See the
/// [module docs](self).
///
/// ```
/// use bowden_core::Scenario;
/// use bowden_rig::{RigConfig, RigSession, SessionState, StopReason};
/// let mut s = RigSession::new(&Scenario::default(), RigConfig::default()).unwrap();
/// s.connect(0.0).unwrap();
/// assert_eq!(s.poll_output().unwrap(), b"C\rS8\rO\r");
/// s.arm(0.0).unwrap();
/// assert_eq!(s.state(), SessionState::Arming);
/// // The input-timeout pre-flight clears the flags (0x9B), then run (0x88).
/// let out = s.poll_output().unwrap();
/// assert!(out.starts_with(b"t14189B00000000000000\rt14188800000000000000\r"));
/// // Nobody answers: 15 ms after the first request the watchdog stops it,
/// // sending motor off until it gives up on the echo and closes.
/// for k in 1..=3 {
///     s.tick(k as f64 * 0.005);
/// }
/// assert_eq!(s.stop_reason(), Some(StopReason::Watchdog { ms: 15.0 }));
/// assert_eq!(s.state(), SessionState::Stopping);
/// for k in 4..=6 {
///     s.tick(k as f64 * 0.005);
/// }
/// assert_eq!(s.state(), SessionState::Idle);
/// let out = s.poll_output().unwrap();
/// let off = b"t14188000000000000000\r";
/// assert!(out.ends_with(&[&off[..], off, off, b"C\r"].concat()));
/// ```
#[derive(Clone, Debug)]
pub struct RigSession {
    config: RigConfig,
    scenario: Scenario,
    torque_limit_nm: f64,
    adapter: HostAdapter,
    state: SessionState,
    stop_reason: Option<StopReason>,
    out: Vec<u8>,
    open_replies_expected: usize,
    open_replies_pending: usize,
    unwrapper: EncoderUnwrapper,
    motor: Option<MotorReading>,
    secondary_counts: Option<i64>,
    zero_motor_counts: i64,
    zero_secondary_counts: i64,
    run_echo_seen: bool,
    /// When the oldest request not yet followed by a valid reply went out.
    awaiting_since: Option<f64>,
    /// The same for the secondary encoder's frames.
    secondary_awaiting_since: Option<f64>,
    periods: u64,
    /// Control periods ticked, for the snapshot.
    ticks: u64,
    /// Frames sent, for the snapshot.
    frames_sent: u64,
    off_sent: u32,
    /// The last frames on the bus, both ways, for the raw CAN console.
    frame_log: FrameLog,
    /// The time of the latest call that gave one, s: when a frame is sent.
    clock_secs: f64,
    run: Option<Run>,
    recording: Recording,
    stats: LinkStats,
    last_state1: Option<State1>,
    preflight: Preflight,
    last_run_jog: bool,
    /// The period waiting for its fresh read's reply ([`AngleRead::Fresh`]).
    pending_read: Option<PendingRead>,
}

impl RigSession {
    /// A session that will run `scenario` (a step or a sine) on the rig of
    /// `config`.
    pub fn new(scenario: &Scenario, config: RigConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        if scenario.exp == ExperimentKind::Sweep {
            return Err(ConfigError::SweepNotSupported);
        }
        let torque_limit_nm = config
            .torque_limit_nm
            .min(config.motor.peak_torque_nm)
            .min(scenario.tau_max_nm);
        // The loop clamps to the scenario's limit and advances its observer
        // under the clamped torque: give it the rig's limit.
        let mut scenario = scenario.clone();
        scenario.tau_max_nm = torque_limit_nm;
        Ok(Self {
            unwrapper: EncoderUnwrapper::new(config.motor.encoder_bits),
            adapter: HostAdapter::new(config.adapter),
            config,
            scenario,
            torque_limit_nm,
            state: SessionState::Idle,
            stop_reason: None,
            out: Vec::new(),
            open_replies_expected: 0,
            open_replies_pending: 0,
            motor: None,
            secondary_counts: None,
            zero_motor_counts: 0,
            zero_secondary_counts: 0,
            run_echo_seen: false,
            awaiting_since: None,
            secondary_awaiting_since: None,
            periods: 0,
            ticks: 0,
            frames_sent: 0,
            off_sent: 0,
            frame_log: FrameLog::default(),
            clock_secs: 0.0,
            run: None,
            recording: Recording::default(),
            stats: LinkStats::default(),
            last_state1: None,
            preflight: Preflight::Ready,
            last_run_jog: false,
            pending_read: None,
        })
    }

    /// Where the session is.
    pub fn state(&self) -> SessionState {
        self.state
    }

    /// The calls it takes now.
    pub fn actions(&self) -> Actions {
        Actions {
            target: self.jog().is_some() && self.state == SessionState::Running,
            ..Actions::of(self.state, self.stop_reason)
        }
    }

    /// Its state, the calls it takes now, how its last run stopped and its
    /// counts: what a UI renders.
    pub fn snapshot(&self) -> Snapshot {
        let s = self.stats;
        Snapshot {
            state: self.state,
            actions: self.actions(),
            stop: self.stop_reason,
            jog: self.jog(),
            counts: Counts {
                periods: self.ticks,
                frames_sent: self.frames_sent,
                frames_received: s.frames,
                replies: s.replies,
                garbage_bytes: s.garbage_bytes,
                adapter_errors: s.adapter_errors,
                ignored_frames: s.ignored_frames,
                late_reads: s.late_reads,
            },
        }
    }

    /// Why the last run stopped, until the next `connect()`.
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.stop_reason
    }

    /// The torque limit in force, N·m: the smallest of the configured
    /// limit, the scenario's `tau_max_nm` and the motor's peak.
    pub fn torque_limit_nm(&self) -> f64 {
        self.torque_limit_nm
    }

    /// The configuration.
    pub fn config(&self) -> &RigConfig {
        &self.config
    }

    /// The samples of the current (or last) run.
    pub fn recording(&self) -> &Recording {
        &self.recording
    }

    /// Counters of what came over the link.
    pub fn stats(&self) -> LinkStats {
        self.stats
    }

    /// The latest state-1 reply (temperature, voltage, flags), if any.
    pub fn last_state1(&self) -> Option<State1> {
        self.last_state1
    }

    /// The latest feedback, once a motor reply has arrived (and, with a
    /// secondary encoder, one of its frames).
    pub fn feedback(&self) -> Option<Feedback> {
        let m = self.motor?;
        let motor = &self.config.motor;
        let theta_motor_rad = motor.output_angle_rad(m.counts - self.zero_motor_counts);
        let theta_rad = match self.config.feedback {
            FeedbackSource::MotorEncoder => theta_motor_rad,
            FeedbackSource::SecondaryEncoder { counts_per_rev, .. } => {
                let counts = self.secondary_counts? - self.zero_secondary_counts;
                counts as f64 / f64::from(counts_per_rev) * (2.0 * PI)
            }
        };
        Some(Feedback {
            theta_rad,
            theta_motor_rad,
            omega_rad_s: motor.output_velocity_rad_s(m.state.speed_dps),
            iq_a: motor.iq_a(m.state.iq_raw),
            temperature_c: m.state.temperature_c,
            received_secs: m.received_secs,
        })
    }

    /// The bytes to write to the serial port, if there are any.
    pub fn poll_output(&mut self) -> Option<Vec<u8>> {
        if self.out.is_empty() {
            None
        } else {
            Some(core::mem::take(&mut self.out))
        }
    }

    /// Idle → Connected: opens the adapter at the configured bitrate.
    pub fn connect(&mut self, _now_secs: f64) -> Result<(), SessionError> {
        self.clock_secs = _now_secs;
        self.expect(SessionState::Idle, "connect")?;
        self.stop_reason = None;
        self.out
            .extend_from_slice(&self.adapter.open_bytes(self.config.bitrate));
        self.open_replies_expected = self.adapter.open_replies();
        self.open_replies_pending = self.open_replies_expected;
        self.state = SessionState::Connected;
        Ok(())
    }

    /// Connected → Arming: tells the motor to run (0x88) and reads state 2;
    /// Armed follows when both have answered.
    ///
    /// With [`InputTimeoutCheck::Required`] (the default) arming first
    /// proves the motor's own input-signal timeout: it clears the flags,
    /// holds zero torque for [`PREFLIGHT_HOLD_PERIODS`], sends nothing for
    /// the pause, reads state 1, and goes on only if the input-timeout flag
    /// is set (then cleared); otherwise it stops with
    /// [`StopReason::NoInputTimeout`].
    ///
    /// From Idle after a run that did not end in a disconnect, it opens the
    /// adapter again first (a run closes it when it ends).
    pub fn arm(&mut self, now_secs: f64) -> Result<(), SessionError> {
        self.clock_secs = now_secs;
        if !self.actions().arm {
            return Err(SessionError {
                action: "arm",
                state: self.state,
            });
        }
        if self.state == SessionState::Idle {
            self.connect(now_secs)?;
        }
        self.reset_feedback();
        match self.config.input_timeout_check {
            InputTimeoutCheck::Skipped => self.preflight = Preflight::Ready,
            InputTimeoutCheck::Required { .. } => {
                self.send(LkCommand::ClearErrors);
                self.preflight = Preflight::Clearing { cleared: false };
            }
        }
        self.send(LkCommand::MotorRun);
        self.send(LkCommand::ReadState2);
        self.state = SessionState::Arming;
        self.expect_reply(now_secs);
        Ok(())
    }

    /// Armed → Running: builds the control loop at the measured angle and
    /// sends the first torque command, at t = 0.
    pub fn start(&mut self, now_secs: f64) -> Result<(), SessionError> {
        self.clock_secs = now_secs;
        self.expect(SessionState::Armed, "start")?;
        let source = Source::Experiment(Experiment::from_scenario(&self.scenario));
        let y0 = self.measured_angle();
        self.begin_run(source, y0, self.scenario.dur_s, now_secs);
        Ok(())
    }

    /// Armed → Running, jogging: the reference is a live target
    /// ([`set_jog_target`](Self::set_jog_target),
    /// [`step_jog_target`](Self::step_jog_target)) that starts at the
    /// measured angle, so nothing moves until the target does. The
    /// controller, the observer, the clamp and every safety rule are a
    /// run's; it ends on `stop()`, a fault, or after [`JOG_MAX_S`].
    pub fn start_jog(&mut self, now_secs: f64) -> Result<(), SessionError> {
        self.clock_secs = now_secs;
        self.expect(SessionState::Armed, "jog")?;
        let y0 = self.measured_angle();
        let c = &self.config;
        let jog = Jog::new(
            y0,
            c.angle_min_rad,
            c.angle_max_rad,
            c.jog_speed_rad_s,
            c.jog_step_rad,
        );
        // A minute's room up front; a longer jog grows as it goes.
        self.begin_run(Source::Jog(jog), y0, 60.0, now_secs);
        Ok(())
    }

    /// Sets the jog's target, rad (relative to the angle at arming),
    /// brought inside the angle limits less [`JOG_MARGIN_RAD`]; returns the
    /// target set. Refused unless jogging, and for a target that is not a
    /// number.
    pub fn set_jog_target(&mut self, target_rad: f64) -> Result<f64, SessionError> {
        let state = self.state;
        self.jog_mut()?.set_target(target_rad).ok_or(SessionError {
            action: "jog to a target that is not a number",
            state,
        })
    }

    /// Moves the jog's target by `steps` jog steps (the rig table's
    /// `jog_step_deg`; negative steps move down); returns the target set.
    pub fn step_jog_target(&mut self, steps: f64) -> Result<f64, SessionError> {
        let state = self.state;
        self.jog_mut()?.step_target(steps).ok_or(SessionError {
            action: "jog by a step count that is not a number",
            state,
        })
    }

    /// The jog in progress, if the session is jogging.
    pub fn jog(&self) -> Option<JogReport> {
        match &self.run.as_ref()?.source {
            Source::Jog(jog) => Some(jog.report()),
            Source::Experiment(_) => None,
        }
    }

    /// Whether the current (or last) run is a jog: its recording follows
    /// the user's targets, not an experiment, so it has no Table I metrics.
    pub fn last_run_was_jog(&self) -> bool {
        self.last_run_jog
    }

    fn jog_mut(&mut self) -> Result<&mut Jog, SessionError> {
        let state = self.state;
        match self.run.as_mut().map(|run| &mut run.source) {
            Some(Source::Jog(jog)) if state == SessionState::Running => Ok(jog),
            _ => Err(SessionError {
                action: "set a jog target outside a jog",
                state,
            }),
        }
    }

    /// The angle a run starts from: the latest feedback's (0 before any).
    fn measured_angle(&self) -> f64 {
        self.feedback().map_or(0.0, |f| f.theta_rad)
    }

    /// Running from `y0`, the measured angle, with the reference `source`.
    fn begin_run(&mut self, source: Source, y0: f64, room_s: f64, now_secs: f64) {
        self.last_run_jog = matches!(source, Source::Jog(_));
        self.run = Some(Run {
            control: ControlLoop::from_scenario(&self.scenario, y0),
            source,
            t0_secs: now_secs,
        });
        self.recording.clear();
        self.recording.angle_read = self.config.angle_read;
        // Room for the whole run up front (an experiment ends at dur_s), so
        // the loop's memory does not grow as it records. dur_s is at most
        // 60 s today; past the most rows a recording can be read back with,
        // a run grows as it goes.
        let periods = room_s / self.scenario.h_secs();
        self.recording
            .reserve((periods.min(MAX_CSV_ROWS as f64) as usize).saturating_add(2));
        self.state = SessionState::Running;
        self.period(now_secs);
    }

    /// Stops the motor (0x80) and ends the session: through Stopping, then
    /// Idle once the motor echoes (or after `off_attempts` frames). Nothing
    /// happens when Idle.
    pub fn stop(&mut self, _now_secs: f64) {
        self.clock_secs = _now_secs;
        self.begin_stop(StopReason::Requested);
    }

    /// Sends motor off (0x80), closes the adapter and goes Idle at once,
    /// from any state but Idle: for when the port is about to go away.
    pub fn disconnect(&mut self, _now_secs: f64) {
        self.clock_secs = _now_secs;
        if self.state == SessionState::Idle {
            return;
        }
        if self.state != SessionState::Stopping {
            self.stop_reason = Some(StopReason::Disconnected);
        }
        self.send(LkCommand::MotorOff);
        self.finish();
    }

    /// One control period; call it every `h` seconds.
    pub fn tick(&mut self, now_secs: f64) {
        self.clock_secs = now_secs;
        self.ticks += 1;
        match self.state {
            SessionState::Idle | SessionState::Connected => {}
            SessionState::Arming => {
                if self.watchdog_expired(now_secs) {
                    return;
                }
                self.arming_period(now_secs);
            }
            SessionState::Armed => {
                if self.watchdog_expired(now_secs) {
                    return;
                }
                self.send(LkCommand::ReadState2);
                self.poll_state1();
                self.expect_reply(now_secs);
            }
            SessionState::Running => {
                if self.watchdog_expired(now_secs) {
                    return;
                }
                // A read that was not answered and not woken for: its
                // period is commanded now, before the next one reads.
                self.command_late();
                if self.state == SessionState::Running {
                    self.period(now_secs);
                }
            }
            SessionState::Stopping => {
                if self.off_sent >= self.config.off_attempts {
                    self.finish();
                } else {
                    self.send(LkCommand::MotorOff);
                    self.off_sent += 1;
                }
            }
        }
    }

    /// When the watchdog would stop the session if nothing valid arrives
    /// first, in the caller's time; `None` when nothing is awaited. A host
    /// whose control period is longer than the watchdog calls [`watch`]
    /// then, so that the watchdog acts in time, not at the next tick.
    ///
    /// [`watch`]: Self::watch
    pub fn watchdog_deadline(&self) -> Option<f64> {
        if !self.is_armed() {
            return None;
        }
        let w = self.config.watchdog_ms * 1e-3;
        [self.awaiting_since, self.secondary_awaiting_since]
            .into_iter()
            .flatten()
            .map(|since| since + w)
            .reduce(f64::min)
    }

    /// When the host should wake between ticks, in the caller's time: the
    /// watchdog's deadline ([`watchdog_deadline`](Self::watchdog_deadline))
    /// or, with [`AngleRead::Fresh`], the deadline of a read not yet
    /// answered, whichever comes first; `None` when neither is pending.
    /// A host sleeps until the next period or this, and calls
    /// [`watch`](Self::watch) when this comes first.
    pub fn wake_deadline(&self) -> Option<f64> {
        let read = self.pending_read.map(|p| p.deadline_secs);
        match (self.watchdog_deadline(), read) {
            (Some(w), Some(r)) => Some(w.min(r)),
            (w, r) => w.or(r),
        }
    }

    /// Whether a period waits for its fresh read's reply: a host that can
    /// wake on bytes arriving hands them to [`receive`](Self::receive) at
    /// once and writes what it then has to say (the period's command).
    pub fn awaiting_read(&self) -> bool {
        self.pending_read.is_some()
    }

    /// Between ticks: stops (sending motor off) if a request has gone
    /// unanswered for the watchdog's time; otherwise, a fresh read still
    /// unanswered at its deadline has its period commanded on the latest
    /// angle there is (counted in [`LinkStats::late_reads`]). Sends nothing
    /// otherwise.
    pub fn watch(&mut self, now_secs: f64) {
        self.clock_secs = now_secs;
        if self.is_armed()
            && !self.watchdog_expired(now_secs)
            && self
                .pending_read
                .is_some_and(|p| now_secs >= p.deadline_secs - 1e-9)
        {
            self.command_late();
        }
    }

    /// The frames logged after sequence number `after` (all that are kept,
    /// the last [`FRAME_LOG_LEN`], with `None`), oldest first.
    pub fn frames_since(&self, after: Option<u64>) -> impl Iterator<Item = &LoggedFrame> {
        self.frame_log.since(after)
    }

    /// Bytes read from the serial port, in any chunking.
    pub fn receive(&mut self, bytes: &[u8], now_secs: f64) {
        self.clock_secs = now_secs;
        for event in self.adapter.decode(bytes) {
            match event {
                LinkEvent::Frame(frame) => self.receive_frame(&frame, now_secs),
                LinkEvent::Ack => self.on_adapter_reply(false),
                LinkEvent::Error => self.on_adapter_reply(true),
                LinkEvent::BusError(error) => self.on_bus_error(error),
                LinkEvent::Garbage { bytes } => self.stats.garbage_bytes += bytes,
                LinkEvent::Other => {}
            }
        }
    }

    /// The host saw a USB transfer fail (a stall it cleared, a transfer
    /// that did not complete in time): a fault, with motor off, from any
    /// state but Idle.
    pub fn link_fault(&mut self, fault: LinkFault, now_secs: f64) {
        self.clock_secs = now_secs;
        self.stats.adapter_errors += 1;
        self.begin_stop(StopReason::LinkFault(fault));
    }

    /// Frames sent and not yet echoed by the adapter (gs_usb; 0 for the
    /// serial protocols). A host closing a gs_usb channel waits, a little,
    /// for this to reach 0, so that the channel's reset cannot drop a
    /// motor off the adapter has taken but not yet put on the bus.
    pub fn tx_in_flight(&self) -> u32 {
        self.adapter.tx_in_flight()
    }

    /// The wire format of the adapter's transfers: `None` for a byte
    /// stream, `Some(n)` when each write must be one transfer of exactly
    /// `n` bytes (gs_usb's host frames).
    pub fn out_transfer_len(&self) -> Option<usize> {
        self.adapter.out_transfer_len()
    }

    /// One frame from the bus, already decoded.
    pub fn receive_frame(&mut self, frame: &CanFrame, now_secs: f64) {
        self.clock_secs = now_secs;
        self.stats.frames += 1;
        self.frame_log.push(now_secs, Direction::Received, *frame);
        if let FeedbackSource::SecondaryEncoder { id, .. } = self.config.feedback {
            if frame.standard_id() == Some(id) {
                match SecondaryEncoderFrame::from_frame(frame) {
                    Some(reading) => self.on_secondary(reading),
                    None => self.stats.ignored_frames += 1,
                }
                return;
            }
        }
        match LkReply::from_frame(frame) {
            Ok((motor, reply)) if motor == self.config.motor_id => {
                self.stats.replies += 1;
                self.on_reply(reply, now_secs);
            }
            _ => self.stats.ignored_frames += 1,
        }
    }

    fn expect(&self, state: SessionState, action: &'static str) -> Result<(), SessionError> {
        if self.state == state {
            Ok(())
        } else {
            Err(SessionError {
                action,
                state: self.state,
            })
        }
    }

    fn is_armed(&self) -> bool {
        matches!(
            self.state,
            SessionState::Arming | SessionState::Armed | SessionState::Running
        )
    }

    fn send(&mut self, command: LkCommand) {
        self.frames_sent += 1;
        let frame = command.to_frame(self.config.motor_id);
        self.frame_log.push(self.clock_secs, Direction::Sent, frame);
        self.out
            .extend_from_slice(&self.adapter.frame_bytes(&frame));
    }

    /// A request went out at `now`: the watchdog runs from the oldest one
    /// since the last valid reply.
    fn expect_reply(&mut self, now_secs: f64) {
        self.awaiting_since.get_or_insert(now_secs);
        if matches!(
            self.config.feedback,
            FeedbackSource::SecondaryEncoder { .. }
        ) {
            self.secondary_awaiting_since.get_or_insert(now_secs);
        }
    }

    fn poll_state1(&mut self) {
        if self
            .periods
            .is_multiple_of(u64::from(self.config.state1_every))
        {
            self.send(LkCommand::ReadState1);
        }
        self.periods += 1;
    }

    /// Stops, and returns true, when a watchdog has run out: a request has
    /// waited the watchdog's time for a valid reply.
    fn watchdog_expired(&mut self, now_secs: f64) -> bool {
        let ms = self.config.watchdog_ms;
        // Within a nanosecond: periods of 5 ms add up to 15 ms only nearly.
        let late = |since: Option<f64>| since.is_some_and(|t| now_secs - t >= ms * 1e-3 - 1e-9);
        if late(self.awaiting_since) {
            self.begin_stop(StopReason::Watchdog { ms });
            return true;
        }
        if late(self.secondary_awaiting_since) {
            self.begin_stop(StopReason::SecondaryWatchdog { ms });
            return true;
        }
        false
    }

    /// A period of a run that starts at `now_secs`: its command at once on
    /// the latest reply ([`AngleRead::Reply`]), or a fresh read whose reply
    /// the command waits for ([`AngleRead::Fresh`]).
    fn period(&mut self, now_secs: f64) {
        match self.config.angle_read {
            AngleRead::Reply => self.control_period(now_secs),
            AngleRead::Fresh => {
                if self.backlogged() || self.run_over(now_secs) {
                    return;
                }
                self.send(LkCommand::ReadState2);
                self.expect_reply(now_secs);
                let wait = FRESH_WAIT_PERIODS * self.scenario.h_secs();
                let secondary = matches!(
                    self.config.feedback,
                    FeedbackSource::SecondaryEncoder { .. }
                );
                self.pending_read = Some(PendingRead {
                    period_secs: now_secs,
                    deadline_secs: now_secs + wait,
                    motor_in: false,
                    secondary_in: !secondary,
                });
            }
        }
    }

    /// The period whose fresh read is in (the motor's reply, and the
    /// secondary encoder's frame if the loop closes on it): its command
    /// goes out now, on those angles.
    fn command_if_read(&mut self) {
        if self.state != SessionState::Running {
            return;
        }
        if let Some(p) = self.pending_read.take_if(|p| p.complete()) {
            self.control_period(p.period_secs);
        }
    }

    /// The period whose fresh read is still unanswered, if one is: its
    /// command goes out now on the latest angle there is, counted late.
    fn command_late(&mut self) {
        if let Some(p) = self.pending_read.take() {
            self.stats.late_reads += 1;
            self.control_period(p.period_secs);
        }
    }

    /// Stops, and returns true, when the adapter holds every frame it may
    /// and has echoed none: the bus is not taking them. No further
    /// command; motor off.
    fn backlogged(&mut self) -> bool {
        if !self.adapter.tx_full() {
            return false;
        }
        self.begin_stop(StopReason::LinkFault(LinkFault::Backlog {
            frames: self.adapter.tx_in_flight(),
        }));
        true
    }

    /// Stops, and returns true, when the period starting at `period_secs`
    /// is past the run's end (or there is no run).
    fn run_over(&mut self, period_secs: f64) -> bool {
        let h = self.scenario.h_secs();
        let Some(run) = self.run.as_ref() else {
            self.begin_stop(StopReason::Watchdog {
                ms: self.config.watchdog_ms,
            });
            return true;
        };
        let end_s = match run.source {
            Source::Experiment(_) => self.scenario.dur_s,
            Source::Jog(_) => JOG_MAX_S,
        };
        if period_secs - run.t0_secs > end_s + 0.5 * h {
            self.begin_stop(StopReason::Completed);
            return true;
        }
        false
    }

    /// Computes and sends the torque command of the period that started at
    /// `period_secs`, and records its sample at that time.
    fn control_period(&mut self, period_secs: f64) {
        if self.backlogged() || self.run_over(period_secs) {
            return;
        }
        let feedback = self.feedback();
        let (Some(run), Some(feedback)) = (self.run.as_mut(), feedback) else {
            self.begin_stop(StopReason::Watchdog {
                ms: self.config.watchdog_ms,
            });
            return;
        };
        let t_s = period_secs - run.t0_secs;
        let reference = match &mut run.source {
            Source::Experiment(experiment) => experiment.reference(t_s),
            Source::Jog(jog) => jog.reference(t_s),
        };
        let out = run.control.step(feedback.theta_rad, reference);
        // A diverged controller or observer faults within this period: no
        // command from it goes out, motor off does.
        let diverged = !out.tau_nm.is_finite()
            || !out.vel_hat_rad_s.is_finite()
            || out.vel_hat_rad_s.abs() > DIVERGED_SPEED_FACTOR * self.config.velocity_limit_rad_s;
        if diverged {
            self.begin_stop(StopReason::Diverged {
                vel_hat_rad_s: out.vel_hat_rad_s,
                tau_nm: out.tau_nm,
            });
            return;
        }
        let limit = self.torque_limit_nm;
        let tau_cmd_nm = out.tau_nm.clamp(-limit, limit);
        let iq = self.config.motor.iq_control_for_torque(tau_cmd_nm);
        self.send(LkCommand::Torque(iq));
        self.poll_state1();
        self.expect_reply(self.clock_secs);
        self.recording.push(RigSample {
            t_s,
            ref_rad: reference.pos_rad,
            theta_rad: feedback.theta_rad,
            theta_motor_rad: feedback.theta_motor_rad,
            omega_rad_s: feedback.omega_rad_s,
            vel_hat_rad_s: out.vel_hat_rad_s,
            tau_cmd_nm,
            iq_control: f64::from(iq.get()),
            iq_a: feedback.iq_a,
            temperature_c: f64::from(feedback.temperature_c),
        });
    }

    fn on_bus_error(&mut self, error: crate::gsusb::CanError) {
        if !error.is_fault() {
            return;
        }
        self.stats.adapter_errors += 1;
        if self.is_armed() {
            self.begin_stop(StopReason::BusError(error));
        }
    }

    fn on_adapter_reply(&mut self, error: bool) {
        if self.open_replies_pending > 0 {
            let index = self.open_replies_expected - self.open_replies_pending;
            self.open_replies_pending -= 1;
            // The first line closes a channel that may not be open; Lawicel
            // answers that with BEL. A BEL to `Sn` or `O` is a real refusal.
            if error && index > 0 {
                self.stats.adapter_errors += 1;
                self.abort(StopReason::AdapterRefusedOpen);
            }
            return;
        }
        if error {
            self.stats.adapter_errors += 1;
            if self.is_armed() {
                self.begin_stop(StopReason::AdapterError);
            }
        }
    }

    /// One period of arming: the pre-flight's step, or the run echo and
    /// state 2 it waits for.
    fn arming_period(&mut self, now_secs: f64) {
        match self.preflight {
            Preflight::Clearing { cleared } => {
                if cleared && self.run_echo_seen && self.motor.is_some() {
                    self.preflight = Preflight::Holding {
                        left: PREFLIGHT_HOLD_PERIODS,
                    };
                    self.arming_period(now_secs);
                    return;
                }
                if !cleared {
                    self.send(LkCommand::ClearErrors);
                }
                if !self.run_echo_seen {
                    self.send(LkCommand::MotorRun);
                }
                self.send(LkCommand::ReadState2);
                self.expect_reply(now_secs);
            }
            Preflight::Holding { left } => {
                if left == 0 {
                    let pause_ms = match self.config.input_timeout_check {
                        InputTimeoutCheck::Required { pause_ms } => pause_ms,
                        InputTimeoutCheck::Skipped => 0.0,
                    };
                    self.preflight = Preflight::Pausing {
                        until: now_secs + pause_ms * 1e-3,
                    };
                    return;
                }
                self.send(LkCommand::Torque(IqControl::default()));
                self.expect_reply(now_secs);
                self.preflight = Preflight::Holding { left: left - 1 };
            }
            Preflight::Pausing { until } => {
                if now_secs >= until - 1e-9 {
                    self.send(LkCommand::ReadState1);
                    self.expect_reply(now_secs);
                    self.preflight = Preflight::Reading;
                }
            }
            // The watchdog runs on the question.
            Preflight::Reading => {}
            Preflight::Ready => {
                if !self.run_echo_seen {
                    self.send(LkCommand::MotorRun);
                }
                self.send(LkCommand::ReadState2);
                self.expect_reply(now_secs);
            }
        }
    }

    /// A state 1 (or the answer to a clear) while arming, where the
    /// pre-flight reads it: true when it was taken.
    fn preflight_reply(&mut self, reply: LkReply, now_secs: f64) -> bool {
        match (self.preflight, reply) {
            (Preflight::Clearing { .. }, LkReply::ErrorsCleared(s)) => {
                self.last_state1 = Some(s);
                if s.errors.is_empty() {
                    self.preflight = Preflight::Clearing { cleared: true };
                } else {
                    // A flag that does not clear is an active fault.
                    self.begin_stop(StopReason::MotorError(s.errors));
                }
                true
            }
            (Preflight::Reading, LkReply::State1(s)) => {
                self.last_state1 = Some(s);
                let others = ErrorFlags(s.errors.0 & !ErrorFlags::INPUT_TIMEOUT.0);
                if !others.is_empty() {
                    self.begin_stop(StopReason::MotorError(others));
                } else if !s.errors.contains(ErrorFlags::INPUT_TIMEOUT) {
                    let pause_ms = match self.config.input_timeout_check {
                        InputTimeoutCheck::Required { pause_ms } => pause_ms,
                        InputTimeoutCheck::Skipped => 0.0,
                    };
                    self.begin_stop(StopReason::NoInputTimeout { pause_ms });
                } else {
                    // Proven: clear it, run again, and arm on fresh replies.
                    self.preflight = Preflight::Ready;
                    self.run_echo_seen = false;
                    self.motor = None;
                    self.send(LkCommand::ClearErrors);
                    self.send(LkCommand::MotorRun);
                    self.send(LkCommand::ReadState2);
                    self.expect_reply(now_secs);
                }
                true
            }
            // The clear after the proof: it must leave no flag.
            (Preflight::Ready, LkReply::ErrorsCleared(s)) => {
                self.last_state1 = Some(s);
                if !s.errors.is_empty() {
                    self.begin_stop(StopReason::MotorError(s.errors));
                }
                true
            }
            _ => false,
        }
    }

    fn on_reply(&mut self, reply: LkReply, now_secs: f64) {
        if self.state == SessionState::Arming {
            self.awaiting_since = None;
            if self.preflight_reply(reply, now_secs) {
                return;
            }
        }
        match self.state {
            SessionState::Idle | SessionState::Connected => return,
            SessionState::Stopping => {
                if reply == LkReply::MotorOff {
                    self.finish();
                }
                return;
            }
            SessionState::Arming | SessionState::Armed | SessionState::Running => {}
        }
        self.awaiting_since = None;
        match reply {
            LkReply::MotorRun => self.run_echo_seen = true,
            LkReply::State2(state) | LkReply::Torque(state) => {
                let counts = self.unwrapper.update(state.encoder);
                self.motor = Some(MotorReading {
                    state,
                    counts,
                    received_secs: now_secs,
                });
                self.check_limits();
                // A fresh read answered: its period's command goes out now
                // (with a secondary encoder, once its frame is in too).
                if matches!(reply, LkReply::State2(_)) {
                    if let Some(p) = self.pending_read.as_mut() {
                        p.motor_in = true;
                    }
                    self.command_if_read();
                }
            }
            LkReply::State1(s) | LkReply::ErrorsCleared(s) => {
                self.last_state1 = Some(s);
                if !s.errors.is_empty() {
                    self.begin_stop(StopReason::MotorError(s.errors));
                } else if s.motor_state == MotorState::Off && self.state != SessionState::Arming {
                    self.begin_stop(StopReason::MotorReportedOff);
                }
            }
            LkReply::MotorOff | LkReply::MotorStop | LkReply::MultiTurnAngle(_) => {}
        }
        self.maybe_armed();
    }

    fn on_secondary(&mut self, reading: SecondaryEncoderFrame) {
        if !self.is_armed() {
            return;
        }
        if reading.flags.is_fault() {
            self.begin_stop(StopReason::SecondaryFault);
            return;
        }
        self.secondary_awaiting_since = None;
        self.secondary_counts = Some(i64::from(reading.counts));
        self.check_limits();
        if let Some(p) = self.pending_read.as_mut() {
            p.secondary_in = true;
        }
        self.command_if_read();
        self.maybe_armed();
    }

    /// Arming → Armed once the run echo and the feedback are in; the angle
    /// there becomes zero.
    fn maybe_armed(&mut self) {
        if self.state != SessionState::Arming
            || self.preflight != Preflight::Ready
            || !self.run_echo_seen
        {
            return;
        }
        let Some(motor) = self.motor else { return };
        let secondary_ready = match self.config.feedback {
            FeedbackSource::MotorEncoder => true,
            FeedbackSource::SecondaryEncoder { .. } => self.secondary_counts.is_some(),
        };
        if !secondary_ready {
            return;
        }
        self.zero_motor_counts = motor.counts;
        self.zero_secondary_counts = self.secondary_counts.unwrap_or(0);
        self.periods = 0;
        self.state = SessionState::Armed;
    }

    fn check_limits(&mut self) {
        if !matches!(self.state, SessionState::Armed | SessionState::Running) {
            return;
        }
        let Some(f) = self.feedback() else { return };
        let c = &self.config;
        let limits = c.angle_min_rad..=c.angle_max_rad;
        // Both angles: with a secondary encoder, a slipping cable shows as
        // the motor running away while θs stays put.
        if let Some(theta_rad) = [f.theta_rad, f.theta_motor_rad]
            .into_iter()
            .find(|theta| !limits.contains(theta))
        {
            self.begin_stop(StopReason::AngleLimit { theta_rad });
        } else if f.omega_rad_s.abs() > c.velocity_limit_rad_s {
            self.begin_stop(StopReason::VelocityLimit {
                omega_rad_s: f.omega_rad_s,
            });
        }
    }

    /// Sends motor off and enters Stopping (from any state but Idle and
    /// Stopping).
    fn begin_stop(&mut self, reason: StopReason) {
        if matches!(self.state, SessionState::Idle | SessionState::Stopping) {
            return;
        }
        self.stop_reason = Some(reason);
        self.run = None;
        self.pending_read = None;
        self.send(LkCommand::MotorOff);
        self.off_sent = 1;
        self.state = SessionState::Stopping;
    }

    /// Sends motor off, closes and goes Idle at once.
    fn abort(&mut self, reason: StopReason) {
        if self.state == SessionState::Idle {
            return;
        }
        self.stop_reason = Some(reason);
        self.send(LkCommand::MotorOff);
        self.finish();
    }

    /// Closes the adapter and goes Idle.
    fn finish(&mut self) {
        self.out.extend_from_slice(&self.adapter.close_bytes());
        self.run = None;
        self.pending_read = None;
        self.open_replies_pending = 0;
        self.reset_feedback();
        self.state = SessionState::Idle;
    }

    fn reset_feedback(&mut self) {
        self.unwrapper.reset();
        self.motor = None;
        self.secondary_counts = None;
        self.zero_motor_counts = 0;
        self.zero_secondary_counts = 0;
        self.run_echo_seen = false;
        self.awaiting_since = None;
        self.secondary_awaiting_since = None;
        self.periods = 0;
        self.off_sent = 0;
    }
}
