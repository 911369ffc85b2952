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
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", name(cmd)))?;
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
                child.kill().ok();
                child.wait().ok();
                // The readers are left behind: a grandchild may still hold
                // the pipes open.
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
