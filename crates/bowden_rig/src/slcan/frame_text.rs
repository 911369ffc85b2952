//! The text form of a frame, `tIIILDD…`, `TIIIIIIIILDD…`, `rIIIL`,
//! `RIIIIIIIIL`, with an optional 4-digit millisecond timestamp.

use alloc::vec::Vec;

use super::SlcanError;
use crate::frame::{CanFrame, Id};
use crate::hex;

/// Parses a frame line (without its CR). `timestamps` admits the optional
/// four trailing hex digits that adapters add after `Z1`.
pub(super) fn parse(line: &[u8], timestamps: bool) -> Result<(CanFrame, Option<u16>), SlcanError> {
    let Some((&kind, rest)) = line.split_first() else {
        return Err(SlcanError::UnknownCommand(0));
    };
    let bad_length = SlcanError::BadLength {
        command: kind,
        len: line.len(),
    };
    let (extended, remote) = match kind {
        b't' => (false, false),
        b'T' => (true, false),
        b'r' => (false, true),
        b'R' => (true, true),
        _ => return Err(SlcanError::UnknownCommand(kind)),
    };
    let id_len = if extended { 8 } else { 3 };
    let (id_digits, rest) = rest.split_at_checked(id_len).ok_or(bad_length)?;
    let raw = hex::parse(id_digits).ok_or(SlcanError::BadHex)?;
    let id = Id::new(raw, extended).ok_or(SlcanError::IdOutOfRange(raw))?;
    let (&dlc_digit, rest) = rest.split_first().ok_or(bad_length)?;
    let dlc = hex::nibble(dlc_digit).ok_or(SlcanError::BadHex)?;
    if usize::from(dlc) > CanFrame::MAX_DATA {
        return Err(SlcanError::BadDlc(dlc));
    }
    let dlc = usize::from(dlc);
    let (frame, rest) = if remote {
        (CanFrame::new_remote(id, dlc), rest)
    } else {
        let (digits, rest) = rest.split_at_checked(2 * dlc).ok_or(bad_length)?;
        let mut data = [0u8; 8];
        for (byte, pair) in data.iter_mut().zip(digits.chunks_exact(2)) {
            // Two hex digits always fit in a byte.
            *byte = hex::parse(pair).ok_or(SlcanError::BadHex)? as u8;
        }
        (CanFrame::new(id, data.get(..dlc).unwrap_or(&[])), rest)
    };
    let frame = frame.ok_or(bad_length)?;
    let timestamp = match rest.len() {
        0 => None,
        // Four hex digits always fit in a u16.
        4 if timestamps => Some(hex::parse(rest).ok_or(SlcanError::BadHex)? as u16),
        _ => return Err(bad_length),
    };
    Ok((frame, timestamp))
}

/// Appends the frame's text (without a CR).
pub(super) fn encode(frame: &CanFrame, timestamp_ms: Option<u16>, out: &mut Vec<u8>) {
    let kind = match (frame.is_extended(), frame.is_remote()) {
        (false, false) => b't',
        (true, false) => b'T',
        (false, true) => b'r',
        (true, true) => b'R',
    };
    out.push(kind);
    let id_digits = if frame.is_extended() { 8 } else { 3 };
    hex::push(out, frame.id().as_raw(), id_digits);
    // The DLC is 0–8 by construction.
    hex::push(out, frame.dlc() as u32, 1);
    for &b in frame.data() {
        hex::push(out, u32::from(b), 2);
    }
    if let Some(ts) = timestamp_ms {
        hex::push(out, u32::from(ts), 4);
    }
}
