//! `bowden rig --pty`: the virtual rig (an emulated adapter and LK motor on
//! the scenario's plant) behind a pseudo-terminal, for `bowden drive`,
//! python-can or any serial client.
//!
//! The tty's path goes alone on stdout's first line; the log goes to stderr
//! (see [`rig_log`](crate::rig_log)). Time is the process's monotonic clock,
//! in seconds since start: bytes read from the pty are given to
//! [`VirtualRig::receive`] at the time they were read, the plant is advanced
//! at least every millisecond, and whatever the rig answers is written back.
//! Ctrl-C, SIGTERM or SIGHUP end it with exit code 0.

use std::process::ExitCode;

use bowden_rig::{VirtualRig, VirtualRigConfig};

use crate::rig_args::DeviceFlags;
use crate::ScenarioArgs;

/// The options of `bowden rig`.
#[derive(clap::Args)]
pub struct RigArgs {
    /// Serve on a pseudo-terminal and print its path (e.g. /dev/pts/3) alone on the first line.
    #[arg(long)]
    pty: bool,
    /// The emulated adapter and motor (the emulated motor replies on 0x180 + id, as V2.36 has it).
    #[command(flatten)]
    device: DeviceFlags,
    /// The emulated motor's input-signal timeout, ms: with no command for this long while on, it drops the torque and sets errorState bit 7 (0: off, as a motor that was never configured).
    #[arg(long, value_name = "MS", default_value_t = 50.0)]
    input_timeout_ms: f64,
    #[command(flatten)]
    scenario: ScenarioArgs,
}

/// Serves until interrupted.
pub fn serve(args: &RigArgs) -> Result<ExitCode, String> {
    if !args.pty {
        return Err("`bowden rig` needs a transport: `--pty` (the only one so far)".into());
    }
    let scenario = args.scenario.build()?;
    let timeout = args.input_timeout_ms;
    if !(timeout.is_finite() && (0.0..=1000.0).contains(&timeout)) {
        return Err(format!(
            "--input-timeout-ms {timeout}: allowed: 0 (off) to 1000"
        ));
    }
    let (adapter, motor_id) = args.device.read()?;
    if adapter.serial.is_none() {
        return Err(format!(
            "--adapter {}: a pty is a serial line, and {} is a USB device; the pty rig speaks slcan or usbcana",
            adapter.name, adapter.label
        ));
    }
    let config = VirtualRigConfig {
        adapter: adapter.protocol,
        motor_id,
        input_timeout_ms: (timeout > 0.0).then_some(timeout),
        ..VirtualRigConfig::default()
    };
    platform::serve(
        VirtualRig::new(&scenario, config),
        adapter.name,
        motor_id.get(),
    )
}

#[cfg(unix)]
mod platform {
    use std::io::{ErrorKind, Read, Write};
    use std::process::ExitCode;
    use std::time::{Duration, Instant};

    use bowden_rig::VirtualRig;
    use nix::poll::{poll, PollFd, PollFlags, PollTimeout};

    use crate::pty::Pty;
    use crate::rig_log::RigLog;
    use crate::signals::Interrupt;

    /// Output kept while the client does not read, at most; beyond it the
    /// oldest bytes go (a client that stopped reading has lost them anyway).
    const MAX_PENDING: usize = 64 * 1024;

    pub fn serve(mut rig: VirtualRig, adapter: &str, motor_id: u8) -> Result<ExitCode, String> {
        let interrupt = Interrupt::install()?;
        let mut pty = Pty::open()?;
        let start = Instant::now();
        {
            let mut stdout = std::io::stdout().lock();
            writeln!(stdout, "{}", pty.path.display())
                .and_then(|()| stdout.flush())
                .map_err(|e| format!("cannot write the tty path: {e}"))?;
        }
        eprintln!(
            "bowden rig: serving {adapter} with motor {motor_id} on {}; Ctrl-C stops",
            pty.path.display()
        );
        let mut log = RigLog::default();
        let mut pending: Vec<u8> = Vec::new();
        let mut buf = [0u8; 4096];
        while !interrupt.is_set() {
            let mut events = PollFlags::POLLIN;
            if !pending.is_empty() {
                events |= PollFlags::POLLOUT;
            }
            let mut fds = [PollFd::new(pty.master_fd(), events)];
            // EINTR (a signal) just ends this wait early.
            let hung_up = poll(&mut fds, PollTimeout::from(1u8))
                .ok()
                .and_then(|_| fds[0].revents())
                .is_some_and(|r| r.contains(PollFlags::POLLHUP));
            let now = start.elapsed().as_secs_f64();
            loop {
                match pty.master.read(&mut buf) {
                    Ok(0) => break,
                    Ok(n) => rig.receive(&buf[..n], now),
                    Err(e) if e.kind() == ErrorKind::Interrupted => {}
                    // WouldBlock: nothing more; EIO: no client, which the
                    // slave we hold open should prevent.
                    Err(_) => break,
                }
            }
            rig.advance(now);
            log.update(&rig, now);
            if let Some(bytes) = rig.poll_output() {
                pending.extend_from_slice(&bytes);
            }
            write_pending(&mut pty, &mut pending);
            if hung_up {
                // Nothing to wait on: do not spin.
                std::thread::sleep(Duration::from_millis(1));
            }
        }
        eprintln!("bowden rig: stopped by a signal");
        Ok(ExitCode::SUCCESS)
    }

    /// Writes what the master takes now; keeps the rest for later.
    fn write_pending(pty: &mut Pty, pending: &mut Vec<u8>) {
        while !pending.is_empty() {
            match pty.master.write(pending) {
                Ok(0) => break,
                Ok(n) => {
                    pending.drain(..n);
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                // WouldBlock: the client is not reading; EIO: no client.
                Err(_) => break,
            }
        }
        if pending.len() > MAX_PENDING {
            let excess = pending.len() - MAX_PENDING;
            pending.drain(..excess);
        }
    }
}

#[cfg(not(unix))]
mod platform {
    use std::process::ExitCode;

    use bowden_rig::VirtualRig;

    pub fn serve(_: VirtualRig, _: &str, _: u8) -> Result<ExitCode, String> {
        Err("`bowden rig --pty` needs a Unix pseudo-terminal; this platform has none".into())
    }
}
