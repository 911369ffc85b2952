//! Running child processes, echoing what runs.

use std::path::Path;
use std::process::{Command, Stdio};

/// The error type of xtask: a message for the user.
pub type Result<T> = std::result::Result<T, String>;

/// Runs `cmd` with inherited output; an error if it cannot start or fails.
pub fn run(cmd: &mut Command) -> Result<()> {
    echo(cmd);
    let status = cmd
        .status()
        .map_err(|e| format!("cannot start {}: {e}", name(cmd)))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{} failed ({status})", name(cmd)))
    }
}

/// How long one captured command may run before it is killed: far more than
/// any layer needs (the slowest, a cold build and test, takes a few
/// minutes), so that a hung layer fails with a message instead of eating
/// the CI machine's time.
pub const CAPTURED_LIMIT: std::time::Duration = std::time::Duration::from_secs(20 * 60);

/// Runs `cmd`, streaming its output to ours, and also returns it (stdout and
/// stderr interleaved as they arrive) with whether it succeeded. A command
/// still running after [`CAPTURED_LIMIT`] is killed and is an error.
pub fn run_captured(cmd: &mut Command) -> Result<(bool, String)> {
    run_captured_within(cmd, CAPTURED_LIMIT)
}

/// [`run_captured`] with a time limit of `limit`.
pub fn run_captured_within(
    cmd: &mut Command,
    limit: std::time::Duration,
) -> Result<(bool, String)> {
    use std::io::{BufRead, BufReader, Write};
    use std::sync::mpsc;

    echo(cmd);
    group::lead(cmd);
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", name(cmd)))?;
    let _running = group::Running::of(&child);
    let (tx, rx) = mpsc::channel::<String>();
    let readers: Vec<_> = [
        child
            .stdout
            .take()
            .map(|s| Box::new(s) as Box<dyn std::io::Read + Send>),
        child
            .stderr
            .take()
            .map(|s| Box::new(s) as Box<dyn std::io::Read + Send>),
    ]
    .into_iter()
    .flatten()
    .map(|stream| {
        let tx = tx.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stream).lines().map_while(|l| l.ok()) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        })
    })
    .collect();
    drop(tx);
    let mut out = String::new();
    let mut stdout = std::io::stdout();
    let deadline = std::time::Instant::now() + limit;
    loop {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(line) => {
                writeln!(stdout, "{line}").ok();
                out.push_str(&line);
                out.push('\n');
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                group::kill(&mut child);
                child.wait().ok();
                // The readers are left behind: a process that left the group
                // (setsid) may still hold the pipes open.
                return Err(format!(
                    "{} was still running after {limit:?} and was killed",
                    name(cmd)
                ));
            }
        }
    }
    for r in readers {
        r.join().ok();
    }
    let status = child.wait().map_err(|e| format!("{}: {e}", name(cmd)))?;
    Ok((status.success(), out))
}

/// Each captured command leads a process group of its own, and a timeout
/// kills the group: the processes it started too (cargo's test binaries,
/// node's test files), which outlived a kill of the command alone. The
/// terminal's Ctrl-C then reaches xtask only, which passes it on.
#[cfg(unix)]
mod group {
    use std::os::unix::process::CommandExt;
    use std::process::{Child, Command};
    use std::sync::atomic::{AtomicI32, Ordering};
    use std::sync::Once;

    use nix::sys::signal::{killpg, Signal};
    use nix::unistd::Pid;

    /// The group of the captured command running now; 0 when none is.
    static RUNNING: AtomicI32 = AtomicI32::new(0);

    /// Makes `cmd` start a new process group, the child its leader.
    pub fn lead(cmd: &mut Command) {
        cmd.process_group(0);
        static HANDLER: Once = Once::new();
        HANDLER.call_once(|| {
            // Ctrl-C (and, with ctrlc's `termination`, SIGTERM and SIGHUP):
            // the layer's group goes with xtask.
            let set = ctrlc::set_handler(|| {
                kill_group(RUNNING.load(Ordering::SeqCst));
                eprintln!("xtask: interrupted; the running layer was killed");
                std::process::exit(130);
            });
            if let Err(e) = set {
                eprintln!("xtask: Ctrl-C will not stop a running layer: {e}");
            }
        });
    }

    /// While alive, `child`'s group is the one Ctrl-C kills.
    pub struct Running;

    impl Running {
        pub fn of(child: &Child) -> Self {
            RUNNING.store(group_of(child), Ordering::SeqCst);
            Running
        }
    }

    impl Drop for Running {
        fn drop(&mut self) {
            RUNNING.store(0, Ordering::SeqCst);
        }
    }

    /// Kills `child` and every process of its group.
    pub fn kill(child: &mut Child) {
        kill_group(group_of(child));
        child.kill().ok();
    }

    fn group_of(child: &Child) -> i32 {
        i32::try_from(child.id()).unwrap_or(0)
    }

    fn kill_group(group: i32) {
        if group > 0 {
            killpg(Pid::from_raw(group), Signal::SIGKILL).ok();
        }
    }
}

/// Elsewhere, a timeout kills the command alone.
#[cfg(not(unix))]
mod group {
    use std::process::{Child, Command};

    pub fn lead(_cmd: &mut Command) {}

    pub struct Running;

    impl Running {
        pub fn of(_child: &Child) -> Self {
            Running
        }
    }

    pub fn kill(child: &mut Child) {
        child.kill().ok();
    }
}

/// The first line a command prints, if it runs at all.
pub fn first_line(program: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new(program).args(args).output().ok()?;
    out.status.success().then(|| {
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .next()
            .unwrap_or("")
            .to_string()
    })
}

fn echo(cmd: &Command) {
    let args: Vec<_> = cmd.get_args().map(|a| a.to_string_lossy()).collect();
    eprintln!(
        "+ {} {}",
        cmd.get_program().to_string_lossy(),
        args.join(" ")
    );
}

fn name(cmd: &Command) -> String {
    cmd.get_program().to_string_lossy().into_owned()
}

#[cfg(all(test, unix))]
mod tests {
    use std::process::Command;
    use std::time::{Duration, Instant};

    use super::run_captured_within;

    #[test]
    fn a_command_that_hangs_is_killed_at_the_limit_with_a_message() {
        let started = Instant::now();
        let err = run_captured_within(Command::new("sleep").arg("30"), Duration::from_millis(300))
            .unwrap_err();
        assert!(started.elapsed() < Duration::from_secs(10));
        assert!(
            err.contains("sleep was still running after 300ms and was killed"),
            "{err}"
        );
    }

    /// Whether process `pid` is running (not gone, and not a zombie
    /// waiting for a parent to reap it).
    #[cfg(target_os = "linux")]
    fn running(pid: &str) -> bool {
        std::fs::read_to_string(format!("/proc/{pid}/stat")).is_ok_and(|stat| {
            let state = stat.rsplit_once(") ").map(|(_, rest)| &rest[..1]);
            !matches!(state, Some("Z" | "X"))
        })
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_command_that_hangs_is_killed_with_its_children() {
        // A shell that starts a sleep (as node starts Chromium, or cargo a
        // test binary) and waits for it; the sleep's pid goes to a file.
        let pidfile = std::env::temp_dir().join(format!("xtask-grandchild-{}", std::process::id()));
        let script = format!("sleep 300 & echo $! > '{}'; wait", pidfile.display());
        let err = run_captured_within(
            Command::new("sh").args(["-c", &script]),
            Duration::from_millis(500),
        )
        .unwrap_err();
        assert!(err.contains("was killed"), "{err}");
        let pid = std::fs::read_to_string(&pidfile).unwrap();
        std::fs::remove_file(&pidfile).ok();
        let pid = pid.trim();
        let deadline = Instant::now() + Duration::from_secs(5);
        while running(pid) && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(20));
        }
        assert!(!running(pid), "the grandchild {pid} outlived its layer");
    }

    #[test]
    fn a_command_within_the_limit_returns_its_output() {
        let (ok, out) = run_captured_within(
            Command::new("sh").args(["-c", "echo one; echo two >&2"]),
            Duration::from_secs(60),
        )
        .unwrap();
        assert!(ok);
        assert!(out.contains("one\n") && out.contains("two\n"), "{out}");
    }
}
