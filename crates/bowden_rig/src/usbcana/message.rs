//! The packets of the USB-CAN-A protocol.

use alloc::vec::Vec;

use super::{checksum, Settings, FIXED, FIXED_LEN, START, STATUS_CODE};
use crate::frame::{CanFrame, Id};

/// One packet of the USB-CAN-A protocol.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UsbCanAMessage {
    /// A CAN frame (both directions).
    Frame(CanFrame),
    /// A settings packet (host → adapter).
    Settings(Settings),
    /// A status packet: a request from the host (counts zero) or the
    /// adapter's answer.
    Status {
        /// Byte 3: the receive error count.
        rx_errors: u8,
        /// Byte 4: the transmit error count.
        tx_errors: u8,
    },
}

impl UsbCanAMessage {
    /// The packet's bytes.
    pub fn encode(&self) -> Vec<u8> {
        match self {
            Self::Frame(frame) => encode_frame(frame),
            Self::Settings(s) => s.encode().to_vec(),
            Self::Status {
                rx_errors,
                tx_errors,
            } => {
                let mut p = [0u8; FIXED_LEN];
                p[0] = START;
                p[1] = FIXED;
                p[2] = STATUS_CODE;
                p[3] = *rx_errors;
                p[4] = *tx_errors;
                p[FIXED_LEN - 1] = checksum(&p);
                p.to_vec()
            }
        }
    }
}

/// The variable-length data packet of `frame`:
/// `AA, 0xC0 | ext << 5 | rtr << 4 | dlc, id (LE, 2 or 4 bytes), data, 55`.
pub fn encode_frame(frame: &CanFrame) -> Vec<u8> {
    let mut out = Vec::with_capacity(17);
    // The DLC is 0–8 by construction.
    let mut kind = 0xC0 | frame.dlc() as u8;
    if frame.is_extended() {
        kind |= 1 << 5;
    }
    if frame.is_remote() {
        kind |= 1 << 4;
    }
    out.push(START);
    out.push(kind);
    match frame.id() {
        Id::Standard(id) => out.extend_from_slice(&id.as_raw().to_le_bytes()),
        Id::Extended(id) => out.extend_from_slice(&id.as_raw().to_le_bytes()),
    }
    out.extend_from_slice(frame.data());
    out.push(FIXED);
    out
}
