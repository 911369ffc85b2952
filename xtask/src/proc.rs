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

/// Runs `cmd`, streaming its output to ours, and also returns it (stdout and
/// stderr interleaved as they arrive) with whether it succeeded.
pub fn run_captured(cmd: &mut Command) -> Result<(bool, String)> {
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
    for line in rx {
        writeln!(stdout, "{line}").ok();
        out.push_str(&line);
        out.push('\n');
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
