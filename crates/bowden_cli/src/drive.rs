//! `bowden drive`: runs a [`RigSession`] natively over a serial port, the
//! virtual rig's pty or a real USB-CAN adapter, at the scenario's control
//! rate (200 Hz by default).
//!
//! It connects, arms, waits for the armed state, starts the experiment (a
//! step or a sine) and ticks on a drift-free [`Schedule`]: each period reads
//! whatever the port has, gives it to the session, ticks, and writes what
//! the session answers. It runs until the session is Idle again: the
//! experiment ended after `dur_s`, or a safety stop. Ctrl-C (or SIGTERM,
//! SIGHUP) calls `stop()` and keeps ticking until the motor has been sent
//! motor off (0x80) and the adapter closed. The recording goes to `--out`
//! in every case, and one summary line to stdout.
//!
//! | exit | when |
//! |---|---|
//! | 0 | the experiment finished |
//! | 1 | a safety stop (watchdog, limit, motor error, adapter error) or the port failed; the reason is printed |
//! | 2 | bad input: a bad link, `--set`, port or output path; nothing was sent |
//! | 130 | Ctrl-C: the motor was sent motor off |

use std::fs::File;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use bowden_core::math::rad_to_deg;
use bowden_rig::{RigConfig, RigSession, SessionState, StopReason};

use crate::rig_args::{motor_id, motor_id_parser, AdapterArg};
use crate::schedule::Schedule;
use crate::serial_link::{default_stop_bits, SerialLink};
use crate::signals::Interrupt;
use crate::ScenarioArgs;

/// The options of `bowden drive`.
#[derive(clap::Args)]
pub struct DriveArgs {
    /// The serial port: the virtual rig's pty (`bowden rig --pty`) or an adapter (/dev/ttyACM0, /dev/ttyUSB0, COM3).
    #[arg(long, value_name = "PATH")]
    port: String,
    /// The adapter's protocol.
    #[arg(long, value_enum)]
    adapter: AdapterArg,
    /// The motor's ID: commands go to 0x140 + N; replies on 0x140 + N or 0x180 + N are both accepted.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = motor_id_parser())]
    motor_id: u8,
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Where to write the recording as CSV (written after a stop too).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The experiment's length, s: the same as `--set dur_s=S`, applied last.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    duration_s: Option<String>,
    /// Stop bits on the serial line: 2 for usbcana (as canusb.c), 1 for slcan, unless given.
    #[arg(long, value_name = "1|2")]
    stop_bits: Option<u8>,
    /// Torque limit, N·m (at most the motor's 2.5; the scenario's tau_max_nm also applies).
    #[arg(long, value_name = "NM")]
    torque_limit_nm: Option<f64>,
    /// Soft angle limit, ± degrees from the angle at arming (default 180).
    #[arg(long, value_name = "DEG")]
    angle_limit_deg: Option<f64>,
    /// Velocity limit at the output, deg/s (default 1146, 20 rad/s).
    #[arg(long, value_name = "DEG_S")]
    velocity_limit_deg_s: Option<f64>,
    /// The watchdog, ms: a command unanswered this long stops the run, whatever the control period (default 15).
    #[arg(long, value_name = "MS")]
    watchdog_ms: Option<f64>,
    /// Take the angle from a secondary-encoder node with this CAN id (e.g. 0x300) instead of the motor's encoder.
    #[arg(long, value_name = "ID", value_parser = parse_can_id)]
    secondary_encoder_id: Option<u16>,
    /// The secondary encoder's counts per output turn (AMT102: 8192).
    #[arg(long, value_name = "N", default_value_t = 8192)]
    secondary_encoder_cpr: u32,
}

/// A standard CAN id, decimal or 0x-hex.
fn parse_can_id(text: &str) -> Result<u16, String> {
    let parsed = match text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        Some(hex) => u16::from_str_radix(hex, 16),
        None => text.parse::<u16>(),
    };
    parsed
        .ok()
        .filter(|id| *id <= 0x7FF)
        .ok_or_else(|| format!("`{text}` is not a standard CAN id; allowed: 0 to 0x7FF"))
}

/// The rig's set-up from the flags; the session validates the limits.
fn rig_config(args: &DriveArgs, adapter: bowden_rig::AdapterKind) -> Result<RigConfig, String> {
    let mut config = RigConfig {
        adapter,
        motor_id: motor_id(args.motor_id)?,
        ..RigConfig::default()
    };
    if let Some(t) = args.torque_limit_nm {
        config.torque_limit_nm = t;
    }
    if let Some(a) = args.angle_limit_deg {
        let a = bowden_core::math::deg_to_rad(a);
        config.angle_min_rad = -a;
        config.angle_max_rad = a;
    }
    if let Some(v) = args.velocity_limit_deg_s {
        config.velocity_limit_rad_s = bowden_core::math::deg_to_rad(v);
    }
    if let Some(ms) = args.watchdog_ms {
        config.watchdog_ms = ms;
    }
    if let Some(id) = args.secondary_encoder_id {
        let id = bowden_rig::StandardId::new(id)
            .ok_or("--secondary-encoder-id: not a standard CAN id")?;
        config.feedback = bowden_rig::FeedbackSource::SecondaryEncoder {
            id,
            counts_per_rev: args.secondary_encoder_cpr,
        };
    }
    config.validate().map_err(|e| format!("rig limits: {e}"))?;
    Ok(config)
}

/// How the loop ended, beyond the session's own stop reason.
enum Ending {
    /// The session went Idle by itself or after Ctrl-C.
    Idle,
    /// The port failed; the session was disconnected (motor off attempted).
    PortFailed(std::io::Error),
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
    let adapter = args.adapter.kind();
    let config = rig_config(args, adapter)?;
    let mut session = RigSession::new(&scenario, config).map_err(|e| e.to_string())?;
    let stop_bits = args.stop_bits.unwrap_or_else(|| default_stop_bits(adapter));
    let mut link = SerialLink::open(&args.port, adapter, stop_bits)?;
    let mut out =
        File::create(&args.out).map_err(|e| format!("--out {}: {e}", args.out.display()))?;
    let interrupt = Interrupt::install()?;

    let start = Instant::now();
    let mut schedule = Schedule::new(scenario.h_secs());
    let (ending, interrupted) = run(&mut session, &mut link, &mut schedule, &interrupt, start);
    // The motor-off bytes are written; let them leave before exiting.
    link.drain().ok();

    let csv = session.recording().to_csv();
    let saved = out
        .write_all(csv.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", args.out.display()));
    println!("{}", summary(&session, &schedule, &ending));
    if let Err(message) = saved {
        eprintln!("bowden: {message}");
        return Ok(ExitCode::FAILURE);
    }
    Ok(match (&ending, session.stop_reason()) {
        (Ending::PortFailed(e), _) => {
            eprintln!("bowden: the serial port failed: {e}; motor off was attempted");
            ExitCode::FAILURE
        }
        (Ending::Idle, Some(StopReason::Completed)) => ExitCode::SUCCESS,
        (Ending::Idle, Some(StopReason::Requested)) if interrupted => ExitCode::from(130),
        (Ending::Idle, reason) => {
            let reason = reason.map_or_else(|| "no reason given".to_string(), |r| r.to_string());
            eprintln!("bowden: safety stop: {reason}");
            ExitCode::FAILURE
        }
    })
}

/// The 200 Hz loop, from connect to Idle. Returns how it ended and whether
/// it was interrupted.
fn run(
    session: &mut RigSession,
    link: &mut SerialLink,
    schedule: &mut Schedule,
    interrupt: &Interrupt,
    start: Instant,
) -> (Ending, bool) {
    let secs = |i: Instant| i.duration_since(start).as_secs_f64();
    let now = secs(Instant::now());
    // Both succeed from a new session (Idle, then Connected).
    session.connect(now).ok();
    session.arm(now).ok();
    if let Err(e) = send(session, link) {
        session.disconnect(now);
        send(session, link).ok();
        return (Ending::PortFailed(e), false);
    }
    let mut interrupted = false;
    loop {
        // Wake for the next period, or sooner for the watchdog when a
        // period is longer than it (h_ms > watchdog_ms).
        let tick_at = schedule.deadline_secs();
        let watch_at = session.watchdog_deadline().filter(|w| *w < tick_at);
        let deadline = start + Duration::from_secs_f64(watch_at.unwrap_or(tick_at).max(0.0));
        if let Some(wait) = deadline.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
        let now = secs(Instant::now());
        let read = link
            .read_available()
            .map(|bytes| session.receive(bytes, now));
        if let Err(e) = read {
            session.disconnect(now);
            send(session, link).ok();
            return (Ending::PortFailed(e), interrupted);
        }
        if watch_at.is_some() && now < tick_at {
            session.watch(now);
            if let Err(e) = send(session, link) {
                session.disconnect(now);
                send(session, link).ok();
                return (Ending::PortFailed(e), interrupted);
            }
            if session.state() == SessionState::Idle {
                return (Ending::Idle, interrupted);
            }
            continue;
        }
        schedule.arrived(now);
        if interrupt.is_set() && !interrupted {
            interrupted = true;
            eprintln!("bowden: interrupted: sending motor off");
            session.stop(now);
        } else if session.state() == SessionState::Armed {
            // Starting sends the first torque command, this period's.
            session.start(now).ok();
        } else {
            session.tick(now);
        }
        if let Err(e) = send(session, link) {
            session.disconnect(now);
            send(session, link).ok();
            return (Ending::PortFailed(e), interrupted);
        }
        if session.state() == SessionState::Idle {
            return (Ending::Idle, interrupted);
        }
    }
}

/// Writes whatever the session has to say.
fn send(session: &mut RigSession, link: &mut SerialLink) -> std::io::Result<()> {
    match session.poll_output() {
        Some(bytes) => link.write_all(&bytes),
        None => Ok(()),
    }
}

/// `drive: N samples, final angle X°, <why it stopped>, period jitter p99 P ms, max J ms (…)`.
fn summary(session: &RigSession, schedule: &Schedule, ending: &Ending) -> String {
    let r = session.recording();
    let angle = r
        .theta_rad
        .last()
        .map_or_else(|| "none".to_string(), |t| format!("{:.2}°", rad_to_deg(*t)));
    let reason = match (ending, session.stop_reason()) {
        (Ending::PortFailed(_), _) => "the serial port failed".to_string(),
        (Ending::Idle, Some(r)) => r.to_string(),
        (Ending::Idle, None) => "stopped".to_string(),
    };
    let stats = session.stats();
    format!(
        "drive: {} samples, final angle {angle}, {reason}, period jitter p99 {:.2} ms, max {:.2} ms \
         ({} periods skipped, {} late starts moved the grid; {} replies, {} garbage bytes)",
        r.len(),
        schedule.p99_jitter_secs().unwrap_or(0.0) * 1e3,
        schedule.max_jitter_secs() * 1e3,
        schedule.skipped(),
        schedule.regridded(),
        stats.replies,
        stats.garbage_bytes,
    )
}
