//! `bowden drive` against `bowden rig --pty`, two processes and a real
//! pseudo-terminal between them: the default step to 60° converges through
//! either adapter protocol, Ctrl-C, SIGTERM and SIGHUP mid-run exit 130,
//! 143 and 129 after the rig saw motor off, a killed drive leaves its rows
//! and a motor that stops by its own input timeout, a motor without one is
//! refused at arming, and the rig keeps serving when a client closes the
//! port and another opens it.
//!
//! The rig's stderr log (`bowden rig: <t> s: motor off`, see the CLI's
//! `rig_log` module) is how a test sees what reached the motor.
#![cfg(unix)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use bowden_rig::session::CSV_HEADER;
use nix::sys::signal::{kill, Signal};
use nix::unistd::Pid;

const BOWDEN: &str = env!("CARGO_BIN_EXE_bowden");

/// A `bowden rig --pty` process, stopped with SIGTERM when dropped.
struct Rig {
    child: Child,
    tty: String,
    log: Arc<Mutex<Vec<String>>>,
}

impl Rig {
    fn spawn(adapter: &str) -> Self {
        Self::spawn_with(adapter, &[])
    }

    fn spawn_with(adapter: &str, extra: &[&str]) -> Self {
        let mut child = Command::new(BOWDEN)
            .args(["rig", "--pty", "--adapter", adapter])
            .args(extra)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("bowden rig starts");
        let mut stdout = BufReader::new(child.stdout.take().expect("piped stdout"));
        let mut tty = String::new();
        stdout.read_line(&mut tty).expect("the rig prints its tty");
        let tty = tty.trim().to_string();
        assert!(tty.starts_with("/dev/"), "first line: {tty:?}");
        let log = Arc::new(Mutex::new(Vec::new()));
        let lines = Arc::clone(&log);
        let stderr = child.stderr.take().expect("piped stderr");
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                lines.lock().expect("log lock").push(line);
            }
        });
        Self { child, tty, log }
    }

    fn log(&self) -> Vec<String> {
        self.log.lock().expect("log lock").clone()
    }

    /// Waits up to `timeout` for a log line ending in `event`; returns the
    /// lines logged so far.
    fn wait_for(&self, event: &str, timeout: Duration) -> Vec<String> {
        let deadline = Instant::now() + timeout;
        loop {
            let log = self.log();
            if log.iter().any(|l| l.ends_with(event)) || Instant::now() > deadline {
                return log;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Waits up to `timeout` until `n` log lines end in `event`; returns
    /// how many there are then.
    fn wait_for_count(&self, event: &str, n: usize, timeout: Duration) -> usize {
        let deadline = Instant::now() + timeout;
        loop {
            let count = self.log().iter().filter(|l| l.ends_with(event)).count();
            if count >= n || Instant::now() > deadline {
                return count;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// SIGTERM, then the exit status (it must go within a second).
    fn stop(&mut self) -> ExitStatus {
        let pid = Pid::from_raw(i32::try_from(self.child.id()).expect("pid fits"));
        kill(pid, Signal::SIGTERM).ok();
        let deadline = Instant::now() + Duration::from_secs(1);
        loop {
            if let Some(status) = self.child.try_wait().expect("wait for the rig") {
                return status;
            }
            if Instant::now() > deadline {
                self.child.kill().ok();
                panic!("the rig ignored SIGTERM");
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

impl Drop for Rig {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            self.child.kill().ok();
            self.child.wait().ok();
        }
    }
}

fn drive_command(rig: &Rig, adapter: &str, out: &Path, link: &str) -> Command {
    let mut cmd = Command::new(BOWDEN);
    cmd.args([
        "drive",
        "--port",
        &rig.tty,
        "--adapter",
        adapter,
        "--link",
        link,
    ])
    .arg("--out")
    .arg(out)
    .stdin(Stdio::null());
    cmd
}

fn out_path(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    dir.join(name)
}

/// The CSV's header and its last row's `theta_deg` and `t_s`.
fn read_csv(path: &Path) -> (String, f64, f64) {
    let csv = std::fs::read_to_string(path).expect("the recording was written");
    let mut lines = csv.lines();
    // The loop reads a fresh angle each period (the default), and says so.
    assert_eq!(lines.next(), Some("# angle_read=fresh"));
    let header = lines.next().unwrap_or_default().to_string();
    let last = lines.last().expect("at least one sample");
    let fields: Vec<f64> = last
        .split(',')
        .map(|f| f.parse().expect("a number"))
        .collect();
    (header, fields[2], fields[0])
}

fn converges_through(adapter: &str) {
    let mut rig = Rig::spawn(adapter);
    let out = out_path(&format!("converges_{adapter}.csv"));
    let Output {
        status,
        stdout,
        stderr,
    } = drive_command(&rig, adapter, &out, "v=1&dur_s=2")
        .output()
        .expect("bowden drive runs");
    let summary = String::from_utf8_lossy(&stdout);
    assert_eq!(
        status.code(),
        Some(0),
        "{summary}{}",
        String::from_utf8_lossy(&stderr)
    );
    assert!(summary.contains("the experiment finished"), "{summary}");
    // Each period read the angle (0x9C) and then commanded (0xA1): the
    // motor answered both, whether or not a reply came back in time.
    let count = |what: &str| -> usize {
        let at = summary
            .find(what)
            .unwrap_or_else(|| panic!("{what}: {summary}"));
        let digits = summary[..at].trim_end().rsplit(' ').next().unwrap_or("");
        digits
            .parse()
            .unwrap_or_else(|_| panic!("{what}: {summary}"))
    };
    let (samples, replies) = (count("samples"), count("replies"));
    assert!(replies >= 2 * (samples - 1), "{summary}");
    let (header, theta_deg, t_s) = read_csv(&out);
    assert_eq!(header, CSV_HEADER);
    assert!((theta_deg - 60.0).abs() < 4.0, "final angle {theta_deg}°");
    assert!((1.9..=2.01).contains(&t_s), "last sample at {t_s} s");
    let log = rig.wait_for(": motor off", Duration::from_secs(1));
    assert!(log.iter().any(|l| l.ends_with(": motor off")), "{log:?}");
    assert!(rig.stop().success(), "the rig exits 0 on SIGTERM");
}

#[test]
fn slcan_drive_steps_to_60_degrees() {
    converges_through("slcan");
}

#[test]
fn usbcana_drive_steps_to_60_degrees() {
    converges_through("usbcana");
}

#[test]
fn ctrl_c_mid_run_sends_motor_off_and_exits_130() {
    let mut rig = Rig::spawn("slcan");
    let out = out_path("ctrl_c.csv");
    let drive = drive_command(&rig, "slcan", &out, "v=1&dur_s=5")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("bowden drive starts");
    let log = rig.wait_for(": adapter open", Duration::from_secs(2));
    assert!(log.iter().any(|l| l.ends_with(": adapter open")), "{log:?}");
    assert!(!log.iter().any(|l| l.ends_with(": motor off")), "{log:?}");
    std::thread::sleep(Duration::from_millis(500));
    let pid = Pid::from_raw(i32::try_from(drive.id()).expect("pid fits"));
    kill(pid, Signal::SIGINT).expect("SIGINT sent");
    let Output {
        status,
        stdout,
        stderr,
    } = drive.wait_with_output().expect("drive ends");
    let summary = String::from_utf8_lossy(&stdout);
    assert_eq!(
        status.code(),
        Some(130),
        "{summary}{}",
        String::from_utf8_lossy(&stderr)
    );
    assert!(summary.contains("stopped on request"), "{summary}");
    let log = rig.wait_for(": motor off", Duration::from_secs(1));
    assert!(log.iter().any(|l| l.ends_with(": motor off")), "{log:?}");
    // It stopped early and still wrote what it recorded.
    let (header, _, t_s) = read_csv(&out);
    assert_eq!(header, CSV_HEADER);
    assert!(t_s > 0.2 && t_s < 4.0, "last sample at {t_s} s");
    assert!(rig.stop().success(), "the rig exits 0 on SIGTERM");
}

#[test]
fn a_client_can_close_and_reopen_the_pty() {
    let mut rig = Rig::spawn("slcan");
    for run in 0..2 {
        let out = out_path(&format!("reopen_{run}.csv"));
        let done = drive_command(&rig, "slcan", &out, "v=1&dur_s=0.5")
            .output()
            .expect("bowden drive runs");
        assert_eq!(
            done.status.code(),
            Some(0),
            "run {run}: {}",
            String::from_utf8_lossy(&done.stderr)
        );
    }
    let opened = rig
        .log()
        .iter()
        .filter(|l| l.ends_with(": adapter open"))
        .count();
    assert_eq!(opened, 2, "{:?}", rig.log());
    assert!(rig.stop().success(), "the rig exits 0 on SIGTERM");
}

#[test]
fn a_velocity_limit_from_the_command_line_stops_the_motor_and_exits_1() {
    // The 60° step peaks near 500 °/s; a 100 °/s limit must stop it.
    let mut rig = Rig::spawn("slcan");
    let out = out_path("velocity_limit.csv");
    let Output { status, stdout, .. } = drive_command(&rig, "slcan", &out, "v=1&dur_s=2")
        .args(["--velocity-limit-deg-s", "100"])
        .output()
        .expect("bowden drive runs");
    let summary = String::from_utf8_lossy(&stdout);
    assert_eq!(status.code(), Some(1), "{summary}");
    assert!(summary.to_lowercase().contains("velocity"), "{summary}");
    let log = rig.wait_for(": motor off", Duration::from_secs(1));
    assert!(log.iter().any(|l| l.ends_with(": motor off")), "{log:?}");
    let (header, _, _) = read_csv(&out);
    assert_eq!(
        header, CSV_HEADER,
        "the recording is written after a safety stop"
    );
    assert!(rig.stop().success());
}

#[test]
fn a_torque_limit_above_the_motors_is_refused_before_anything_is_sent() {
    let rig = Rig::spawn("slcan");
    let out = out_path("torque_limit.csv");
    let Output { status, stderr, .. } = drive_command(&rig, "slcan", &out, "v=1")
        .args(["--torque-limit-nm", "3"])
        .output()
        .expect("bowden drive runs");
    assert_eq!(status.code(), Some(2));
    let err = String::from_utf8_lossy(&stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("2.5"), "{err}");
    assert!(
        !rig.log().iter().any(|l| l.contains("adapter open")),
        "nothing was sent: {:?}",
        rig.log()
    );
}

/// The data rows of a recording (the header is checked).
fn rows(path: &Path) -> Vec<Vec<f64>> {
    let csv = std::fs::read_to_string(path).expect("the recording exists");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("# angle_read=fresh"));
    assert_eq!(lines.next(), Some(CSV_HEADER));
    lines
        .map(|l| l.split(',').map(|f| f.parse().expect("a number")).collect())
        .collect()
}

#[test]
fn a_killed_drive_leaves_every_row_and_the_motors_own_timeout_stops_it() {
    // SIGKILL: nothing of drive's runs after it, so no motor off. What is
    // left is what it wrote as it went, and the motor's input timeout.
    let rig = Rig::spawn("slcan");
    let out = out_path("killed.csv");
    let mut drive = drive_command(&rig, "slcan", &out, "v=2&dur_s=5")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("bowden drive starts");
    rig.wait_for(": adapter open", Duration::from_secs(2));
    // The pre-flight (about 0.12 s), then a second of the run.
    std::thread::sleep(Duration::from_millis(1100));
    let rows_before = rows(&out).len();
    drive.kill().expect("SIGKILL sent");
    let killed_at = Instant::now();
    drive.wait().expect("drive is gone");
    // The first timeout is the pre-flight's own (then cleared); the second
    // is the kill's.
    let timed_out = ": input timeout: torque dropped";
    let count = rig.wait_for_count(timed_out, 2, Duration::from_secs(1));
    let noticed = killed_at.elapsed();
    let log = rig.log();
    assert_eq!(count, 2, "{log:?}");
    assert!(noticed < Duration::from_millis(500), "{noticed:?}");
    assert!(
        !log.iter().any(|l| l.ends_with(": motor off")),
        "nobody sent motor off: {log:?}"
    );
    // Every row written before the kill is there, 200 a second of the run.
    let rows = rows(&out);
    assert!(
        rows.len() >= rows_before && rows_before >= 120,
        "{rows_before} then {}",
        rows.len()
    );
    let t_last = rows.last().map(|r| r[0]).unwrap_or_default();
    assert!(t_last > 0.6 && t_last < 2.0, "last row at {t_last} s");
    for pair in rows.windows(2) {
        assert!(pair[1][0] > pair[0][0], "time increases: {pair:?}");
    }
}

#[test]
fn sigterm_and_sighup_stop_the_motor_and_exit_with_their_own_codes() {
    for (signal, code) in [(Signal::SIGTERM, 143), (Signal::SIGHUP, 129)] {
        let rig = Rig::spawn("slcan");
        let out = out_path(&format!("signal_{code}.csv"));
        let drive = drive_command(&rig, "slcan", &out, "v=2&dur_s=5")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("bowden drive starts");
        rig.wait_for(": adapter open", Duration::from_secs(2));
        std::thread::sleep(Duration::from_millis(500));
        let pid = Pid::from_raw(i32::try_from(drive.id()).expect("pid fits"));
        kill(pid, signal).expect("signal sent");
        let done = drive.wait_with_output().expect("drive ends");
        assert_eq!(
            done.status.code(),
            Some(code),
            "{signal}: {}",
            String::from_utf8_lossy(&done.stderr)
        );
        let log = rig.wait_for(": motor off", Duration::from_secs(1));
        assert!(
            log.iter().any(|l| l.ends_with(": motor off")),
            "{signal}: {log:?}"
        );
    }
}

#[test]
fn a_motor_without_its_input_timeout_is_refused_at_arming_unless_skipped() {
    let rig = Rig::spawn_with("slcan", &["--input-timeout-ms", "0"]);
    let out = out_path("no_timeout.csv");
    let Output {
        status,
        stdout,
        stderr,
    } = drive_command(&rig, "slcan", &out, "v=2&dur_s=1")
        .output()
        .expect("bowden drive runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&stdout),
        String::from_utf8_lossy(&stderr)
    );
    assert_eq!(status.code(), Some(1), "{text}");
    assert!(text.contains("enable its input-signal timeout"), "{text}");
    assert_eq!(rows(&out).len(), 0, "nothing ran");
    let log = rig.wait_for(": motor off", Duration::from_secs(1));
    assert!(log.iter().any(|l| l.ends_with(": motor off")), "{log:?}");
    // At the user's explicit word it runs.
    let done = drive_command(&rig, "slcan", &out, "v=2&dur_s=0.5")
        .arg("--skip-input-timeout-check")
        .output()
        .expect("bowden drive runs");
    assert_eq!(
        done.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    assert!(rows(&out).len() > 90);
}

#[test]
fn a_stalled_drive_leaves_the_motor_to_its_own_timeout_and_on_resuming_stops_with_motor_off() {
    // SIGSTOP for 300 ms: before, a whole stall of open loop at the last
    // torque. The motor's timeout drops the torque after 50 ms; when drive
    // resumes, it stops (on the flag or its watchdog) with motor off.
    let rig = Rig::spawn("slcan");
    let out = out_path("stalled.csv");
    let drive = drive_command(&rig, "slcan", &out, "v=2&dur_s=5")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("bowden drive starts");
    rig.wait_for(": adapter open", Duration::from_secs(2));
    std::thread::sleep(Duration::from_millis(700));
    let pid = Pid::from_raw(i32::try_from(drive.id()).expect("pid fits"));
    let timed_out = ": input timeout: torque dropped";
    assert_eq!(
        rig.wait_for_count(timed_out, 1, Duration::ZERO),
        1,
        "the pre-flight's"
    );
    kill(pid, Signal::SIGSTOP).expect("SIGSTOP sent");
    let stopped_at = Instant::now();
    let count = rig.wait_for_count(timed_out, 2, Duration::from_millis(300));
    let noticed = stopped_at.elapsed();
    std::thread::sleep(Duration::from_millis(300).saturating_sub(noticed));
    kill(pid, Signal::SIGCONT).expect("SIGCONT sent");
    assert_eq!(count, 2, "{:?}", rig.log());
    assert!(noticed < Duration::from_millis(250), "{noticed:?}");
    let done = drive.wait_with_output().expect("drive ends");
    let summary = String::from_utf8_lossy(&done.stdout);
    assert_eq!(done.status.code(), Some(1), "{summary}");
    // On resuming, whichever it sees first stops it: the state-1 read with
    // the motor's timeout flag, or its own watchdog, 300 ms overdue. Which
    // comes first depends on what the port had buffered at the stall.
    assert!(
        summary.contains("motor error: input-signal timeout") || summary.contains("watchdog"),
        "{summary}"
    );
    let log = rig.wait_for(": motor off", Duration::from_secs(1));
    assert!(log.iter().any(|l| l.ends_with(": motor off")), "{log:?}");
}
