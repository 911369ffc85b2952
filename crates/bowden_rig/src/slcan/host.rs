//! Host → adapter: the commands a host sends, and their decoder.

use alloc::vec::Vec;

use super::line::LineBuffer;
use super::{frame_text, SlcanBitrate, SlcanError, CR};
use crate::error::Garbage;
use crate::frame::CanFrame;
use crate::hex;

/// One line a host sends to an SLCAN adapter.
///
/// ```
/// use bowden_rig::slcan::HostCommand;
/// use bowden_rig::{CanFrame, StandardId};
/// let frame = CanFrame::new(StandardId::new(0x141).unwrap(), &[0xA1, 0, 0, 0, 0x32, 0, 0, 0]).unwrap();
/// assert_eq!(HostCommand::Transmit(frame).encode(), b"t1418A100000032000000\r");
/// assert_eq!(HostCommand::Open.encode(), b"O\r");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HostCommand {
    /// `Sn`: set the bitrate (only while closed).
    Bitrate(SlcanBitrate),
    /// `O`: open the channel.
    Open,
    /// `L`: open in listen-only mode.
    ListenOnly,
    /// `C`: close the channel.
    Close,
    /// `t`/`T`/`r`/`R`: transmit a frame.
    Transmit(CanFrame),
    /// `V`: ask for the hardware and software version.
    Version,
    /// `F`: ask for the status flags.
    Status,
    /// `Z0`/`Z1`: timestamps on received frames off/on.
    Timestamps(bool),
    /// An empty line (python-can sends one for its unset data bitrate).
    Empty,
}

impl HostCommand {
    /// The line, CR included.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(24);
        self.encode_into(&mut out);
        out
    }

    /// Appends the line, CR included.
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        match self {
            Self::Bitrate(b) => {
                out.push(b'S');
                hex::push(out, u32::from(b.code()), 1);
            }
            Self::Open => out.push(b'O'),
            Self::ListenOnly => out.push(b'L'),
            Self::Close => out.push(b'C'),
            Self::Transmit(frame) => frame_text::encode(frame, None, out),
            Self::Version => out.push(b'V'),
            Self::Status => out.push(b'F'),
            Self::Timestamps(on) => out.extend_from_slice(if *on { b"Z1" } else { b"Z0" }),
            Self::Empty => {}
        }
        out.push(CR);
    }

    /// Parses one line without its CR.
    pub fn parse(line: &[u8]) -> Result<Self, SlcanError> {
        let Some((&command, rest)) = line.split_first() else {
            return Ok(Self::Empty);
        };
        let bad_length = SlcanError::BadLength {
            command,
            len: line.len(),
        };
        let bare = |cmd: Self| {
            if rest.is_empty() {
                Ok(cmd)
            } else {
                Err(bad_length)
            }
        };
        match command {
            b'S' => {
                let [digit] = *rest else {
                    return Err(bad_length);
                };
                digit
                    .checked_sub(b'0')
                    .and_then(SlcanBitrate::from_code)
                    .map(Self::Bitrate)
                    .ok_or(SlcanError::BadBitrate(digit))
            }
            b'O' => bare(Self::Open),
            b'L' => bare(Self::ListenOnly),
            b'C' => bare(Self::Close),
            b'V' => bare(Self::Version),
            b'F' => bare(Self::Status),
            b'Z' => match *rest {
                [b'0'] => Ok(Self::Timestamps(false)),
                [b'1'] => Ok(Self::Timestamps(true)),
                [other] => Err(SlcanError::BadTimestampMode(other)),
                _ => Err(bad_length),
            },
            b't' | b'T' | b'r' | b'R' => {
                frame_text::parse(line, false).map(|(frame, _)| Self::Transmit(frame))
            }
            _ => Err(SlcanError::UnknownCommand(command)),
        }
    }
}

/// Decodes the byte stream a host sends, line by line.
///
/// ```
/// use bowden_rig::slcan::{HostCommand, SlcanHostDecoder};
/// let mut d = SlcanHostDecoder::new();
/// assert!(d.decode(b"O").is_empty()); // no CR yet
/// assert_eq!(d.decode(b"\r"), [Ok(HostCommand::Open)]);
/// let out = d.decode(b"Q\rC\r");
/// assert_eq!(out[0].unwrap_err().bytes, 2);
/// assert_eq!(out[1], Ok(HostCommand::Close));
/// ```
#[derive(Clone, Debug, Default)]
pub struct SlcanHostDecoder {
    lines: LineBuffer,
}

impl SlcanHostDecoder {
    /// A decoder at the start of a line.
    pub fn new() -> Self {
        Self::default()
    }

    /// Decodes `bytes`, continuing any line left open by the last call.
    pub fn decode(&mut self, bytes: &[u8]) -> Vec<Result<HostCommand, Garbage<SlcanError>>> {
        let mut out = Vec::new();
        for &b in bytes {
            self.lines.feed(b, HostCommand::parse, &mut out);
        }
        out
    }
}
