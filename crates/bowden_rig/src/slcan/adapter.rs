//! Adapter → host: acknowledgements, errors, replies and received frames,
//! and their decoder.

use alloc::vec::Vec;

use super::line::LineBuffer;
use super::{frame_text, SlcanError, BEL, CR};
use crate::error::Garbage;
use crate::frame::CanFrame;
use crate::hex;

/// The status flags of the `F` reply (Lawicel).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SlcanStatus(pub u8);

impl SlcanStatus {
    /// Bit 0: the receive FIFO is full.
    pub const RX_FIFO_FULL: u8 = 1 << 0;
    /// Bit 1: the transmit FIFO is full.
    pub const TX_FIFO_FULL: u8 = 1 << 1;
    /// Bit 2: error warning.
    pub const ERROR_WARNING: u8 = 1 << 2;
    /// Bit 3: data overrun.
    pub const DATA_OVERRUN: u8 = 1 << 3;
    /// Bit 5: error passive.
    pub const ERROR_PASSIVE: u8 = 1 << 5;
    /// Bit 6: arbitration lost.
    pub const ARBITRATION_LOST: u8 = 1 << 6;
    /// Bit 7: bus error.
    pub const BUS_ERROR: u8 = 1 << 7;
}

/// One thing an SLCAN adapter sends to the host.
///
/// ```
/// use bowden_rig::slcan::AdapterEvent;
/// use bowden_rig::{CanFrame, StandardId};
/// let frame = CanFrame::new(StandardId::new(0x181).unwrap(), &[0x88, 0, 0, 0, 0, 0, 0, 0]).unwrap();
/// let ev = AdapterEvent::Frame { frame, timestamp_ms: Some(0x1234) };
/// assert_eq!(ev.encode(), b"t181888000000000000001234\r");
/// assert_eq!(AdapterEvent::Error.encode(), [0x07]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdapterEvent {
    /// A frame received from the bus, with its millisecond timestamp when
    /// timestamps are on (`Z1`; it wraps at 60 000).
    Frame {
        /// The frame.
        frame: CanFrame,
        /// Milliseconds, 0–59 999, if the adapter added them.
        timestamp_ms: Option<u16>,
    },
    /// A bare CR: the last command succeeded.
    Ack,
    /// `z\r` / `Z\r`: a standard / extended frame was queued for sending.
    TransmitAck {
        /// True for `Z` (an extended frame).
        extended: bool,
    },
    /// BEL: the last command failed.
    Error,
    /// `Vhhff`: the hardware and software versions.
    Version {
        /// The hardware version byte.
        hardware: u8,
        /// The software version byte.
        software: u8,
    },
    /// `Fxx`: the status flags.
    Status(SlcanStatus),
}

impl AdapterEvent {
    /// The bytes the adapter sends for this event.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(32);
        self.encode_into(&mut out);
        out
    }

    /// Appends the bytes the adapter sends for this event.
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        match self {
            Self::Frame {
                frame,
                timestamp_ms,
            } => frame_text::encode(frame, *timestamp_ms, out),
            Self::Ack => {}
            Self::TransmitAck { extended } => out.push(if *extended { b'Z' } else { b'z' }),
            Self::Error => {
                out.push(BEL);
                return;
            }
            Self::Version { hardware, software } => {
                out.push(b'V');
                hex::push(out, u32::from(*hardware), 2);
                hex::push(out, u32::from(*software), 2);
            }
            Self::Status(s) => {
                out.push(b'F');
                hex::push(out, u32::from(s.0), 2);
            }
        }
        out.push(CR);
    }

    /// Parses one CR-terminated line (without its CR).
    pub fn parse(line: &[u8]) -> Result<Self, SlcanError> {
        let Some((&command, rest)) = line.split_first() else {
            return Ok(Self::Ack);
        };
        let bad_length = SlcanError::BadLength {
            command,
            len: line.len(),
        };
        match command {
            b'z' | b'Z' if rest.is_empty() => Ok(Self::TransmitAck {
                extended: command == b'Z',
            }),
            b't' | b'T' | b'r' | b'R' => {
                frame_text::parse(line, true).map(|(frame, timestamp_ms)| Self::Frame {
                    frame,
                    timestamp_ms,
                })
            }
            b'V' => {
                let [h1, h2, s1, s2] = *rest else {
                    return Err(bad_length);
                };
                // Two hex digits always fit in a byte.
                let hardware = hex::parse(&[h1, h2]).ok_or(SlcanError::BadHex)? as u8;
                let software = hex::parse(&[s1, s2]).ok_or(SlcanError::BadHex)? as u8;
                Ok(Self::Version { hardware, software })
            }
            b'F' => {
                let [a, b] = *rest else {
                    return Err(bad_length);
                };
                let flags = hex::parse(&[a, b]).ok_or(SlcanError::BadHex)? as u8;
                Ok(Self::Status(SlcanStatus(flags)))
            }
            b'z' | b'Z' => Err(bad_length),
            _ => Err(SlcanError::UnknownCommand(command)),
        }
    }
}

/// Decodes the byte stream an SLCAN adapter sends. BEL ends an error reply
/// on its own (no CR follows it).
///
/// ```
/// use bowden_rig::slcan::{AdapterEvent, SlcanAdapterDecoder};
/// let mut d = SlcanAdapterDecoder::new();
/// let events = d.decode(b"\rz\r\x07");
/// assert_eq!(events, [Ok(AdapterEvent::Ack), Ok(AdapterEvent::TransmitAck { extended: false }), Ok(AdapterEvent::Error)]);
/// ```
#[derive(Clone, Debug, Default)]
pub struct SlcanAdapterDecoder {
    lines: LineBuffer,
}

impl SlcanAdapterDecoder {
    /// A decoder at the start of a line.
    pub fn new() -> Self {
        Self::default()
    }

    /// Decodes `bytes`, continuing any line left open by the last call.
    pub fn decode(&mut self, bytes: &[u8]) -> Vec<Result<AdapterEvent, Garbage<SlcanError>>> {
        let mut out = Vec::new();
        for &b in bytes {
            if b == BEL {
                let partial = self.lines.take_partial();
                if partial > 0 {
                    out.push(Err(Garbage {
                        bytes: partial,
                        error: SlcanError::Unterminated,
                    }));
                }
                out.push(Ok(AdapterEvent::Error));
                continue;
            }
            self.lines.feed(b, AdapterEvent::parse, &mut out);
        }
        out
    }
}
