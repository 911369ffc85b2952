//! A streaming decoder for USB-CAN-A bytes, either direction.

use alloc::vec::Vec;

use super::{
    checksum, Settings, UsbCanAError, UsbCanAMessage, FIXED, FIXED_LEN, SETTINGS_CODE, START,
    STATUS_CODE,
};
use crate::error::Garbage;
use crate::frame::{CanFrame, Id};

/// Bytes taken from the input per parsing pass, so that one huge chunk does
/// not grow the buffer beyond a packet plus this.
const CHUNK: usize = 64;

/// Skipped bytes are reported at the latest after this many, so that a
/// stream with no valid packet at all is still reported as it goes.
const MAX_SKIP: usize = 1024;

/// Decodes a USB-CAN-A byte stream into packets.
///
/// Skipped bytes are reported as one [`Garbage`] just before the next packet
/// (or every 1024 bytes), so the events do not depend on how the stream was
/// chunked. At most one partial packet (< 20 bytes) is held between calls.
///
/// A data frame is decoded when its last byte arrives, whatever came before
/// it: a stray `AA 55` claims 20 bytes, so a 20-byte packet is taken only if
/// its type code is known and no whole data frame starts inside it (a real
/// status or settings packet holds counts, codes and zeros, not a frame).
///
/// ```
/// use bowden_rig::usbcana::{Settings, UsbCanADecoder, UsbCanAMessage};
/// use bowden_rig::Bitrate;
/// let mut bytes = vec![0x00, 0xAA, 0x13]; // noise and a false start
/// bytes.extend_from_slice(&Settings::new(Bitrate::Mbps1).encode());
/// let mut d = UsbCanADecoder::new();
/// let events = d.decode(&bytes);
/// assert_eq!(events[0].unwrap_err().bytes, 3);
/// assert_eq!(events[1], Ok(UsbCanAMessage::Settings(Settings::new(Bitrate::Mbps1))));
/// ```
#[derive(Clone, Debug, Default)]
pub struct UsbCanADecoder {
    buf: Vec<u8>,
    skipped: usize,
    first_error: Option<UsbCanAError>,
}

/// What the bytes at the front of the buffer are.
enum Scan {
    /// More bytes are needed to decide.
    Incomplete,
    /// A packet of this many bytes.
    Packet(usize, UsbCanAMessage),
    /// Not a packet: drop one byte and rescan.
    Skip(UsbCanAError),
}

impl UsbCanADecoder {
    /// A decoder hunting for a start byte.
    pub fn new() -> Self {
        Self::default()
    }

    /// Decodes `bytes`, continuing any packet left open by the last call.
    pub fn decode(&mut self, bytes: &[u8]) -> Vec<Result<UsbCanAMessage, Garbage<UsbCanAError>>> {
        let mut out = Vec::new();
        for chunk in bytes.chunks(CHUNK) {
            self.buf.extend_from_slice(chunk);
            self.drain(&mut out);
        }
        out
    }

    fn drain(&mut self, out: &mut Vec<Result<UsbCanAMessage, Garbage<UsbCanAError>>>) {
        let mut start = 0;
        loop {
            let rest = self.buf.get(start..).unwrap_or(&[]);
            if rest.is_empty() {
                break;
            }
            match scan(rest) {
                Scan::Incomplete => break,
                Scan::Packet(len, message) => {
                    self.flush_skipped(out);
                    out.push(Ok(message));
                    start += len;
                }
                Scan::Skip(error) => {
                    self.first_error.get_or_insert(error);
                    self.skipped += 1;
                    start += 1;
                    if self.skipped >= MAX_SKIP {
                        self.flush_skipped(out);
                    }
                }
            }
        }
        self.buf.drain(..start.min(self.buf.len()));
    }

    fn flush_skipped(&mut self, out: &mut Vec<Result<UsbCanAMessage, Garbage<UsbCanAError>>>) {
        if self.skipped > 0 {
            out.push(Err(Garbage {
                bytes: core::mem::take(&mut self.skipped),
                error: self.first_error.take().unwrap_or(UsbCanAError::Unsynced),
            }));
        }
    }
}

/// Classifies the bytes at the front of `b` (never empty).
fn scan(b: &[u8]) -> Scan {
    let (Some(&first), second) = (b.first(), b.get(1).copied()) else {
        return Scan::Incomplete;
    };
    if first != START {
        return Scan::Skip(UsbCanAError::Unsynced);
    }
    let Some(kind) = second else {
        return Scan::Incomplete;
    };
    if kind == FIXED {
        return scan_fixed(b);
    }
    scan_frame(b)
}

/// Classifies `b` (starting `AA`, then a byte that is not `55`) as a data frame.
fn scan_frame(b: &[u8]) -> Scan {
    let Some(&kind) = b.get(1) else {
        return Scan::Incomplete;
    };
    if kind >> 6 != 0b11 {
        return Scan::Skip(UsbCanAError::BadType(kind));
    }
    let dlc = kind & 0x0F;
    if usize::from(dlc) > CanFrame::MAX_DATA {
        return Scan::Skip(UsbCanAError::BadDlc(dlc));
    }
    let extended = kind & (1 << 5) != 0;
    let remote = kind & (1 << 4) != 0;
    let id_len = if extended { 4 } else { 2 };
    let data_len = if remote { 0 } else { usize::from(dlc) };
    let len = 2 + id_len + data_len + 1;
    let Some(packet) = b.get(..len) else {
        return Scan::Incomplete;
    };
    let (Some(id_bytes), Some(data), Some(&trailer)) = (
        packet.get(2..2 + id_len),
        packet.get(2 + id_len..len - 1),
        packet.last(),
    ) else {
        return Scan::Incomplete;
    };
    if trailer != FIXED {
        return Scan::Skip(UsbCanAError::BadTrailer(trailer));
    }
    let raw = id_bytes
        .iter()
        .rev()
        .fold(0u32, |acc, &x| (acc << 8) | u32::from(x));
    let Some(id) = Id::new(raw, extended) else {
        return Scan::Skip(UsbCanAError::IdOutOfRange(raw));
    };
    let frame = if remote {
        CanFrame::new_remote(id, usize::from(dlc))
    } else {
        CanFrame::new(id, data)
    };
    match frame {
        Some(frame) => Scan::Packet(len, UsbCanAMessage::Frame(frame)),
        None => Scan::Skip(UsbCanAError::BadDlc(dlc)),
    }
}

fn scan_fixed(b: &[u8]) -> Scan {
    // Decided as early as the bytes allow: the type code, then a data frame
    // that starts inside and ends within the 20 bytes.
    if let Some(&code) = b.get(2) {
        if code != SETTINGS_CODE && code != STATUS_CODE {
            return Scan::Skip(UsbCanAError::UnknownFixed(code));
        }
    }
    let inside = b.get(..FIXED_LEN).unwrap_or(b);
    for j in 3..inside.len() {
        if inside[j] != START {
            continue;
        }
        let Some(rest) = inside.get(j..) else {
            continue;
        };
        if let Scan::Packet(_, UsbCanAMessage::Frame(_)) = scan_frame(rest) {
            return Scan::Skip(UsbCanAError::Interrupted);
        }
    }
    let Some(packet) = b.get(..FIXED_LEN) else {
        return Scan::Incomplete;
    };
    let Ok(packet) = <&[u8; FIXED_LEN]>::try_from(packet) else {
        return Scan::Incomplete;
    };
    let expected = checksum(packet);
    let found = packet[FIXED_LEN - 1];
    if expected != found {
        return Scan::Skip(UsbCanAError::BadChecksum { expected, found });
    }
    let message = match packet[2] {
        SETTINGS_CODE => match Settings::decode(packet) {
            Ok(s) => UsbCanAMessage::Settings(s),
            Err(e) => return Scan::Skip(e),
        },
        STATUS_CODE => UsbCanAMessage::Status {
            rx_errors: packet[3],
            tx_errors: packet[4],
        },
        other => return Scan::Skip(UsbCanAError::UnknownFixed(other)),
    };
    Scan::Packet(FIXED_LEN, message)
}
