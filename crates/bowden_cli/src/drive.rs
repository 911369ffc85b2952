//! `bowden drive`: runs a [`RigSession`] natively over a serial port (the
//! virtual rig's pty or a real USB-CAN adapter) or, with `--adapter gsusb`,
//! a candleLight's USB endpoints (`usb_link`), at the scenario's control
//! rate (200 Hz by default).
//!
//! It connects, arms, waits for the armed state, starts the experiment (a
//! step or a sine) and ticks on `bowden_rig`'s [`Pacing`], the page's
//! policy too: each period reads
//! whatever the port has, gives it to the session, ticks, and writes what
//! the session answers. It runs until the session is Idle again: the
//! experiment ended after `dur_s`, or a safety stop. Ctrl-C (or SIGTERM,
//! SIGHUP) calls `stop()` and keeps ticking until the motor has been sent
//! motor off (0x80) and the adapter closed. The recording goes to `--out` as
//! the run goes, a row each period, so a process that is killed leaves
//! every row up to the kill; one summary line goes to stdout.
//!
//! Arming first proves the motor's own input-signal timeout (the pre-flight
//! of `bowden_rig::InputTimeoutCheck`): the only safety left when this
//! process is killed or its machine dies. `--skip-input-timeout-check`
//! arms without it.
//!
//! | exit | when |
//! |---|---|
//! | 0 | the experiment finished |
//! | 1 | a safety stop (watchdog, limit, motor error, adapter error, a motor without its input timeout) or the port failed; the reason is printed |
//! | 2 | bad input: a bad link, `--set`, port or output path, or a USB device that is not a usable gs_usb adapter; nothing was sent to the motor |
//! | 130, 143, 129 | Ctrl-C, SIGTERM, SIGHUP (128 + the signal): the motor was sent motor off |

use std::fs::File;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use bowden_core::math::rad_to_deg;
use bowden_rig::pacing::{Due, Pacing};
use bowden_rig::{RigConfig, RigSession, SessionState, StopReason};

use crate::rig_args::{adapters_help, RigFlags};
use crate::serial_link::SerialLink;
use crate::signals::Interrupt;
use crate::usb_link::{LinkError, UsbLink};
use crate::ScenarioArgs;

/// The options of `bowden drive`.
#[derive(clap::Args)]
pub struct DriveArgs {
    /// The serial port: the virtual rig's pty (`bowden rig --pty`) or an adapter (/dev/ttyACM0, /dev/ttyUSB0, COM3). With --adapter gsusb, the USB device: `usb` (the first with a candleLight's USB ids) or VID:PID in hex.
    #[arg(long, value_name = "PATH")]
    port: String,
    /// The rig table's settings: adapter, motor, limits, feedback, pre-flight.
    #[command(flatten)]
    rig: RigFlags,
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Where to write the recording as CSV, a row each period as the run goes (so a killed process leaves its rows).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The experiment's length, s: the same as `--set dur_s=S`, applied last.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    duration_s: Option<String>,
    #[arg(long, value_name = "1|2", help = stop_bits_help())]
    stop_bits: Option<u8>,
}

/// `--stop-bits`'s help: the adapters' own lines are the default.
fn stop_bits_help() -> String {
    format!("Stop bits on the serial line, if an adapter disagrees with its entry [default: the adapter's: {}]", adapters_help())
}

/// The rig's set-up from the flags, through the options the page uses too.
fn rig_config(options: &bowden_rig::RigOptions) -> Result<RigConfig, String> {
    options
        .apply(RigConfig::default())
        .map_err(|e| format!("rig settings: {e}"))
}

/// How long closing a gs_usb channel waits for the adapter's echoes of
/// what it was sent.
const ECHO_WAIT: Duration = Duration::from_millis(50);

/// What the session's bytes travel through.
enum Link {
    Serial(SerialLink),
    Usb {
        link: Box<UsbLink>,
        /// Each OUT transfer is one host frame of this many bytes.
        frame_len: usize,
    },
}

impl Link {
    /// Gives the session what has arrived, without waiting.
    fn receive(&mut self, session: &mut RigSession, now: f64) -> Result<(), LinkError> {
        match self {
            Self::Serial(serial) => serial
                .read_available()
                .map(|bytes| session.receive(bytes, now))
                .map_err(LinkError::Io),
            Self::Usb { link, .. } => link.read_available(|bytes| session.receive(bytes, now)),
        }
    }

    fn write_all(&mut self, bytes: &[u8]) -> Result<(), LinkError> {
        match self {
            Self::Serial(serial) => serial.write_all(bytes).map_err(LinkError::Io),
            Self::Usb { link, frame_len } => link.write_all(bytes, *frame_len),
        }
    }

    /// Lets what was written leave; closes a USB channel (MODE reset) once
    /// the adapter has echoed what it took (motor off), or after
    /// [`ECHO_WAIT`]: a reset could drop a frame not yet on the bus.
    fn finish(&mut self, session: &mut RigSession, start: Instant) {
        match self {
            Self::Serial(serial) => {
                serial.drain().ok();
            }
            Self::Usb { link, .. } => {
                let until = Instant::now() + ECHO_WAIT;
                while session.tx_in_flight() > 0 && Instant::now() < until {
                    let now = start.elapsed().as_secs_f64();
                    if link
                        .read_available(|bytes| session.receive(bytes, now))
                        .is_err()
                    {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(1));
                }
                link.close();
            }
        }
    }
}

/// How the loop ended, beyond the session's own stop reason.
enum Ending {
    /// The session went Idle by itself or after Ctrl-C.
    Idle,
    /// The port failed; the session was disconnected (motor off attempted).
    PortFailed(std::io::Error),
}

/// The CSV file, written a period at a time: every row is in the kernel's
/// hands by the end of its period.
struct CsvOut {
    file: File,
    rows: usize,
    error: Option<std::io::Error>,
}

impl CsvOut {
    /// The file, with its head: how the run reads its angle, and the header.
    fn create(path: &std::path::Path, angle_read: bowden_rig::AngleRead) -> std::io::Result<Self> {
        let mut file = File::create(path)?;
        file.write_all(bowden_rig::session::csv_head(angle_read).as_bytes())?;
        Ok(Self {
            file,
            rows: 0,
            error: None,
        })
    }

    /// Appends the rows recorded since the last call. A write error is kept
    /// for the end and stops the writing, not the run: the loop still owes
    /// the motor its stop.
    fn append(&mut self, recording: &bowden_rig::Recording) {
        if self.error.is_some() {
            return;
        }
        let n = recording.len();
        if n < self.rows {
            // A new run cleared the recording (drive runs one; be safe).
            self.rows = 0;
        }
        if n == self.rows {
            return;
        }
        match self
            .file
            .write_all(recording.csv_rows(self.rows).as_bytes())
        {
            Ok(()) => self.rows = n,
            Err(e) => self.error = Some(e),
        }
    }
}

/// Runs the experiment; `Err` is bad input (exit 2), found before anything
/// was sent.
pub fn drive(args: &DriveArgs) -> Result<ExitCode, String> {
    let mut scenario = args.scenario.build()?;
    if let Some(d) = &args.duration_s {
        scenario
            .set("dur_s", d)
            .map_err(|e| format!("--duration-s: {e}"))?;
    }
    let options = args.rig.options()?;
    let config = rig_config(&options)?;
    let mut session = RigSession::new(&scenario, config).map_err(|e| e.to_string())?;
    let adapter = options.adapter();
    let mut link = match (adapter.serial, session.out_transfer_len()) {
        (Some(mut serial), _) => {
            if let Some(stop_bits) = args.stop_bits {
                serial.stop_bits = stop_bits;
            }
            Link::Serial(SerialLink::open(&args.port, &serial)?)
        }
        (None, Some(frame_len)) => Link::Usb {
            link: Box::new(UsbLink::open(&args.port, adapter, config.bitrate)?),
            frame_len,
        },
        (None, None) => {
            return Err(format!(
                "--adapter {}: {} has neither a serial line nor USB transfers bowden drive knows",
                adapter.name, adapter.label
            ))
        }
    };
    let mut out = CsvOut::create(&args.out, config.angle_read)
        .map_err(|e| format!("--out {}: {e}", args.out.display()))?;
    let interrupt = Interrupt::install()?;

    let start = Instant::now();
    let mut pacing = Pacing::new(scenario.h_secs(), 0.0);
    let ending = run(
        &mut session,
        &mut link,
        &mut pacing,
        &interrupt,
        &mut out,
        start,
    );
    // The motor-off bytes are written; let them leave before exiting.
    link.finish(&mut session, start);
    out.append(session.recording());

    println!("{}", summary(&session, &pacing, &ending));
    if let Some(e) = &out.error {
        eprintln!("bowden: cannot write {}: {e}", args.out.display());
        return Ok(ExitCode::FAILURE);
    }
    Ok(match (&ending, session.stop_reason()) {
        (Ending::PortFailed(e), _) => {
            eprintln!("bowden: the link to the adapter failed: {e}; motor off was attempted");
            ExitCode::FAILURE
        }
        (Ending::Idle, Some(StopReason::Completed)) => ExitCode::SUCCESS,
        (Ending::Idle, Some(StopReason::Requested)) if interrupt.is_set() => {
            ExitCode::from(interrupt.exit_code().unwrap_or(130))
        }
        (Ending::Idle, reason) => {
            let reason = reason.map_or_else(|| "no reason given".to_string(), |r| r.to_string());
            eprintln!("bowden: safety stop: {reason}");
            ExitCode::FAILURE
        }
    })
}

/// A transfer failed. A fault (a stall, a timeout) stops the session, which
/// sends motor off on the next writes: the loop goes on. The port itself
/// failing ends it: motor off, as far as the port still takes bytes.
fn link_failed(
    session: &mut RigSession,
    link: &mut Link,
    now: f64,
    e: LinkError,
) -> Option<Ending> {
    match e {
        LinkError::Fault(fault) => {
            session.link_fault(fault, now);
            None
        }
        LinkError::Io(e) => {
            session.disconnect(now);
            send(session, link).ok();
            Some(Ending::PortFailed(e))
        }
    }
}

/// How often the loop looks for a fresh read's reply while a period waits
/// for it, s: a small part of the read's wait (half a period).
const READ_POLL_SECS: f64 = 0.000_2;

/// The 200 Hz loop, from connect to Idle.
fn run(
    session: &mut RigSession,
    link: &mut Link,
    pacing: &mut Pacing,
    interrupt: &Interrupt,
    out: &mut CsvOut,
    start: Instant,
) -> Ending {
    let secs = |i: Instant| i.duration_since(start).as_secs_f64();
    let now = secs(Instant::now());
    // Both succeed from a new session (Idle, then Connected).
    session.connect(now).ok();
    session.arm(now).ok();
    if let Err(e) = send(session, link) {
        if let Some(ending) = link_failed(session, link, now, e) {
            return ending;
        }
    }
    let mut stopping = false;
    loop {
        // Wake for the next period, or sooner for the watchdog when a
        // period is longer than it (h_ms > watchdog_ms), or for a fresh
        // read's deadline: the pacing says. A fresh read's reply is polled
        // for, not slept through, so that the period's command goes out
        // as soon as the reply is in.
        let mut wake = pacing.wake_secs(session.wake_deadline());
        if session.awaiting_read() {
            wake = wake.min(secs(Instant::now()) + READ_POLL_SECS);
        }
        let deadline = start + Duration::from_secs_f64(wake.max(0.0));
        if let Some(wait) = deadline.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
        let now = secs(Instant::now());
        if let Err(e) = link.receive(session, now) {
            if let Some(ending) = link_failed(session, link, now, e) {
                return ending;
            }
        }
        let measuring = session.state() == SessionState::Running;
        match pacing.due(now, session.wake_deadline(), measuring) {
            Due::Early => {}
            Due::Watchdog => session.watch(now),
            Due::Period { .. } => {
                if interrupt.is_set() && !stopping {
                    stopping = true;
                    eprintln!("bowden: interrupted: sending motor off");
                    session.stop(now);
                } else if session.state() == SessionState::Armed {
                    // Starting sends the first torque command, this period's.
                    session.start(now).ok();
                } else {
                    session.tick(now);
                }
            }
        }
        if let Err(e) = send(session, link) {
            if let Some(ending) = link_failed(session, link, now, e) {
                return ending;
            }
            // The fault's motor off goes out now, not a period later.
            if let Err(e) = send(session, link) {
                if let Some(ending) = link_failed(session, link, now, e) {
                    return ending;
                }
            }
        }
        out.append(session.recording());
        if session.state() == SessionState::Idle {
            return Ending::Idle;
        }
    }
}

/// Writes whatever the session has to say.
fn send(session: &mut RigSession, link: &mut Link) -> Result<(), LinkError> {
    match session.poll_output() {
        Some(bytes) => link.write_all(&bytes),
        None => Ok(()),
    }
}

/// `drive: N samples, final angle X°, <why it stopped>, period jitter p99 P ms, max J ms (…)`.
fn summary(session: &RigSession, pacing: &Pacing, ending: &Ending) -> String {
    let r = session.recording();
    let angle = r
        .theta_rad
        .last()
        .map_or_else(|| "none".to_string(), |t| format!("{:.2}°", rad_to_deg(*t)));
    let reason = match (ending, session.stop_reason()) {
        (Ending::PortFailed(_), _) => "the link to the adapter failed".to_string(),
        (Ending::Idle, Some(r)) => r.to_string(),
        (Ending::Idle, None) => "stopped".to_string(),
    };
    let stats = session.stats();
    let periods = pacing.stats();
    format!(
        "drive: {} samples, final angle {angle}, {reason}, period jitter p99 {:.2} ms, max {:.2} ms \
         ({} periods skipped, {} late starts moved the grid; {} replies, {} garbage bytes, \
         {} periods commanded late)",
        r.len(),
        periods.p99_jitter_secs.unwrap_or(0.0) * 1e3,
        periods.max_jitter_secs * 1e3,
        periods.skipped,
        periods.regridded,
        stats.replies,
        stats.garbage_bytes,
        stats.late_reads,
    )
}
