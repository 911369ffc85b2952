//! Why a frame is not an LK command or reply.

use core::fmt;

use crate::error::ErrorKind;

/// Why a CAN frame could not be read as an LK command or reply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LkError {
    /// An extended identifier: LK uses standard frames only.
    Extended,
    /// A remote frame: LK uses data frames only.
    Remote,
    /// A DLC other than 8.
    BadLength(usize),
    /// An identifier outside 0x141–0x160 (commands) or 0x141–0x160 and
    /// 0x181–0x1A0 (replies).
    NotAMotor(u16),
    /// A command byte this crate does not handle.
    UnknownCommand(u8),
    /// An iqControl beyond ±2048.
    IqOutOfRange(i16),
}

impl LkError {
    /// The broad class of the problem.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Self::Extended | Self::Remote | Self::NotAMotor(_) | Self::UnknownCommand(_) => {
                ErrorKind::Unsupported
            }
            Self::BadLength(_) => ErrorKind::Length,
            Self::IqOutOfRange(_) => ErrorKind::Value,
        }
    }
}

impl fmt::Display for LkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Extended => f.write_str("an extended frame; LK frames are standard"),
            Self::Remote => f.write_str("a remote frame; LK frames carry data"),
            Self::BadLength(n) => write!(f, "DLC {n}; LK frames have DLC 8"),
            Self::NotAMotor(id) => write!(f, "identifier 0x{id:03X} is not an LK motor's"),
            Self::UnknownCommand(c) => write!(f, "command byte 0x{c:02X} is not handled"),
            Self::IqOutOfRange(iq) => write!(f, "iqControl {iq} is beyond ±2048"),
        }
    }
}
