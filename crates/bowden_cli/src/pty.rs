//! A pseudo-terminal for the virtual rig: the master side is ours, the
//! slave side (`/dev/pts/N`) is the "serial port" a client opens.
//!
//! The slave is put in raw mode (`cfmakeraw`: no echo, no line discipline,
//! no CR/LF translation), so SLCAN's `\r` and USB-CAN-A's binary bytes pass
//! untouched in both directions. The process also keeps the slave open:
//! without that, the master reads EIO (a hang-up) whenever no client has the
//! tty open, and a client closing and reopening the port would hang the
//! server up.

use std::fs::File;
use std::os::fd::{AsFd, BorrowedFd, OwnedFd};
use std::path::PathBuf;

use nix::fcntl::{fcntl, FcntlArg, OFlag};
use nix::pty::openpty;
use nix::sys::termios::{cfmakeraw, tcgetattr, tcsetattr, SetArg};
use nix::unistd::ttyname;

/// An open pseudo-terminal pair. See the [module docs](self).
#[derive(Debug)]
pub struct Pty {
    /// The master side, non-blocking.
    pub master: File,
    /// Held open so that the master never sees a hang-up between clients.
    _slave: OwnedFd,
    /// The slave's path, for the client.
    pub path: PathBuf,
}

impl Pty {
    /// Opens a pair, puts the slave in raw mode and the master in
    /// non-blocking mode.
    pub fn open() -> Result<Self, String> {
        let pair =
            openpty(None, None).map_err(|e| format!("cannot open a pseudo-terminal: {e}"))?;
        let mut termios =
            tcgetattr(&pair.slave).map_err(|e| format!("cannot read the pty's settings: {e}"))?;
        cfmakeraw(&mut termios);
        tcsetattr(&pair.slave, SetArg::TCSANOW, &termios)
            .map_err(|e| format!("cannot put the pty in raw mode: {e}"))?;
        fcntl(&pair.master, FcntlArg::F_SETFL(OFlag::O_NONBLOCK))
            .map_err(|e| format!("cannot make the pty non-blocking: {e}"))?;
        let path = ttyname(&pair.slave).map_err(|e| format!("cannot name the pty: {e}"))?;
        Ok(Self {
            master: File::from(pair.master),
            _slave: pair.slave,
            path,
        })
    }

    /// The master's descriptor, for `poll`.
    pub fn master_fd(&self) -> BorrowedFd<'_> {
        self.master.as_fd()
    }
}
