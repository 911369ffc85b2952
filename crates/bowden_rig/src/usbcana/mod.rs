//! The "USB-CAN-A" / Seeed USB-CAN Analyzer binary protocol (a CH340 serial
//! bridge at 2 000 000 baud), both directions.
//!
//! - **Data frame**, both directions: `AA`, a type byte
//!   `0xC0 | ext << 5 | rtr << 4 | dlc`, the identifier little-endian (2
//!   bytes standard, 4 extended), the data, `55`. An 8-byte standard frame
//!   is 13 bytes.
//! - **Settings frame**, host → adapter, 20 bytes:
//!   `AA 55 12 speed frametype filter×4 mask×4 mode 01 00 00 00 00 checksum`,
//!   checksum = (sum of bytes 2..=18) & 0xFF. See [`Settings`].
//! - **Status frame**, 20 bytes: the host asks with `AA 55 04 00 00 …` and
//!   the adapter answers in the same layout. python-can's comments put the
//!   receive and transmit error counts in bytes 3 and 4 (an inference: not
//!   documented by the vendor).
//!
//! The adapter sends no acknowledgement for either. [`UsbCanADecoder`]
//! decodes both directions: it hunts for `AA`, checks the type byte, the
//! trailer or the checksum, and on any mismatch drops the `AA` and rescans
//! from the byte after it, so a false start never swallows a real frame.
//!
//! ```
//! use bowden_rig::usbcana::{encode_frame, UsbCanADecoder, UsbCanAMessage};
//! use bowden_rig::{CanFrame, StandardId};
//! let frame = CanFrame::new(StandardId::new(0x141).unwrap(), &[0x80, 0, 0, 0, 0, 0, 0, 0]).unwrap();
//! let bytes = encode_frame(&frame);
//! assert_eq!(bytes, [0xAA, 0xC8, 0x41, 0x01, 0x80, 0, 0, 0, 0, 0, 0, 0, 0x55]);
//! let mut d = UsbCanADecoder::new();
//! assert_eq!(d.decode(&bytes), [Ok(UsbCanAMessage::Frame(frame))]);
//! ```
//!
//! Sources: python-can 4.6.1 `can/interfaces/seeedstudio/seeedstudio.py`
//! (what python-can writes and how it reads); `effibot/waveshare_cpp`
//! `doc/USB-CAN-A/canusb.c`. See `../shared/research/hardware.md` §2(b).

mod decoder;
mod error;
mod message;
mod settings;

pub use decoder::UsbCanADecoder;
pub use error::UsbCanAError;
pub use message::{encode_frame, UsbCanAMessage};
pub use settings::{FrameType, Mode, Settings};

/// The first byte of every packet.
pub const START: u8 = 0xAA;
/// The second byte of a 20-byte fixed packet, and the last byte of a data frame.
pub const FIXED: u8 = 0x55;
/// The length of a settings or status packet.
pub const FIXED_LEN: usize = 20;
/// The type code of a settings packet (byte 2).
pub const SETTINGS_CODE: u8 = 0x12;
/// The type code of a status packet (byte 2).
pub const STATUS_CODE: u8 = 0x04;

/// The checksum of a fixed packet: the sum of bytes 2..=18, modulo 256.
pub fn checksum(packet: &[u8; FIXED_LEN]) -> u8 {
    packet
        .get(2..FIXED_LEN - 1)
        .unwrap_or(&[])
        .iter()
        .fold(0u8, |sum, &b| sum.wrapping_add(b))
}
