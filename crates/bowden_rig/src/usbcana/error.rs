//! Why USB-CAN-A bytes were skipped.

use core::fmt;

use crate::error::ErrorKind;

/// Why bytes from a USB-CAN-A stream could not be decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UsbCanAError {
    /// Bytes before any `AA` start byte.
    Unsynced,
    /// The byte after `AA` is neither `55` nor a data-frame type (`0b11xxxxxx`).
    BadType(u8),
    /// A data-frame type with a DLC beyond 8.
    BadDlc(u8),
    /// A data frame that does not end with `55`.
    BadTrailer(u8),
    /// A fixed packet whose checksum does not match.
    BadChecksum {
        /// The checksum of the bytes.
        expected: u8,
        /// The checksum in the packet.
        found: u8,
    },
    /// A fixed packet with a type code other than settings (0x12) or status (0x04).
    UnknownFixed(u8),
    /// A settings packet with an unknown speed, frame-type or mode code.
    BadSettings(u8),
    /// A standard identifier beyond 0x7FF or an extended one beyond 29 bits.
    IdOutOfRange(u32),
    /// A 20-byte packet's start with a whole data frame inside its 20 bytes:
    /// a false start, or a packet cut short.
    Interrupted,
}

impl UsbCanAError {
    /// The broad class of the problem.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Self::Unsynced | Self::BadType(_) | Self::BadTrailer(_) | Self::Interrupted => {
                ErrorKind::Syntax
            }
            Self::BadDlc(_) => ErrorKind::Length,
            Self::BadChecksum { .. } => ErrorKind::Checksum,
            Self::UnknownFixed(_) => ErrorKind::Unsupported,
            Self::BadSettings(_) | Self::IdOutOfRange(_) => ErrorKind::Value,
        }
    }
}

impl fmt::Display for UsbCanAError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Unsynced => f.write_str("bytes before a start byte 0xAA"),
            Self::BadType(t) => write!(f, "0x{t:02X} after 0xAA is not a packet type"),
            Self::BadDlc(d) => write!(f, "DLC {d} is more than 8"),
            Self::BadTrailer(b) => write!(f, "a data frame ends with 0x{b:02X}, not 0x55"),
            Self::BadChecksum { expected, found } => {
                write!(f, "checksum 0x{found:02X} should be 0x{expected:02X}")
            }
            Self::UnknownFixed(c) => write!(f, "unknown 20-byte packet type 0x{c:02X}"),
            Self::BadSettings(b) => write!(f, "settings byte 0x{b:02X} is not a known code"),
            Self::IdOutOfRange(id) => write!(f, "identifier 0x{id:X} is out of range"),
            Self::Interrupted => {
                f.write_str("a 20-byte packet's start is followed by a whole data frame")
            }
        }
    }
}
