//! Why an SLCAN line was skipped.

use core::fmt;

use crate::error::ErrorKind;

/// Why an SLCAN line could not be decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlcanError {
    /// The first character is not a command this decoder knows.
    UnknownCommand(u8),
    /// The line is too short or too long for its command.
    BadLength {
        /// The command character.
        command: u8,
        /// The line's length without its CR.
        len: usize,
    },
    /// A character that should be a hex digit is not one.
    BadHex,
    /// `Sn` with n outside 0–8.
    BadBitrate(u8),
    /// `Zn` with n other than 0 or 1.
    BadTimestampMode(u8),
    /// A standard identifier beyond 0x7FF or an extended one beyond 29 bits.
    IdOutOfRange(u32),
    /// A DLC digit beyond 8.
    BadDlc(u8),
    /// More than [`MAX_LINE`](super::MAX_LINE) bytes without a CR.
    LineTooLong,
    /// Bytes that a BEL cut short.
    Unterminated,
}

impl SlcanError {
    /// The broad class of the problem.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Self::UnknownCommand(_) | Self::BadHex | Self::Unterminated => ErrorKind::Syntax,
            Self::BadLength { .. } | Self::BadDlc(_) => ErrorKind::Length,
            Self::BadBitrate(_) | Self::BadTimestampMode(_) | Self::IdOutOfRange(_) => {
                ErrorKind::Value
            }
            Self::LineTooLong => ErrorKind::Overflow,
        }
    }
}

/// A byte as people read it: `'t'` when printable, `0x07` otherwise.
struct Char(u8);

impl fmt::Display for Char {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_ascii_graphic() {
            write!(f, "'{}'", char::from(self.0))
        } else {
            write!(f, "0x{:02X}", self.0)
        }
    }
}

impl fmt::Display for SlcanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::UnknownCommand(c) => write!(f, "unknown command {}", Char(c)),
            Self::BadLength { command, len } => {
                write!(
                    f,
                    "a {} line cannot be {len} characters long",
                    Char(command)
                )
            }
            Self::BadHex => f.write_str("a character that should be a hex digit is not one"),
            Self::BadBitrate(c) => write!(f, "S{} is not a bitrate (S0–S8)", Char(c)),
            Self::BadTimestampMode(c) => {
                write!(f, "Z{} is not a timestamp mode (Z0 or Z1)", Char(c))
            }
            Self::IdOutOfRange(id) => write!(f, "identifier 0x{id:X} is out of range"),
            Self::BadDlc(d) => write!(f, "DLC {d} is more than 8"),
            Self::LineTooLong => write!(f, "a line longer than {} bytes", super::MAX_LINE),
            Self::Unterminated => f.write_str("a line cut short by BEL"),
        }
    }
}
