//! The 20-byte settings packet that configures the adapter.

use super::{checksum, UsbCanAError, FIXED, FIXED_LEN, SETTINGS_CODE, START};
use crate::bitrate::Bitrate;

/// Which identifiers the adapter is set up for (byte 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FrameType {
    /// 0x01: standard 11-bit identifiers.
    Standard,
    /// 0x02: extended 29-bit identifiers.
    Extended,
}

/// The adapter's operating mode (byte 13).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// 0x00: send and receive on the bus.
    Normal,
    /// 0x01: frames sent come straight back; nothing reaches the bus.
    Loopback,
    /// 0x02: listen only; nothing is sent.
    Silent,
    /// 0x03: loopback and silent.
    LoopbackSilent,
}

impl Mode {
    fn code(self) -> u8 {
        match self {
            Self::Normal => 0,
            Self::Loopback => 1,
            Self::Silent => 2,
            Self::LoopbackSilent => 3,
        }
    }

    fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(Self::Normal),
            1 => Some(Self::Loopback),
            2 => Some(Self::Silent),
            3 => Some(Self::LoopbackSilent),
            _ => None,
        }
    }
}

/// The settings packet:
/// `AA 55 12 speed frametype filter×4 mask×4 mode 01 00 00 00 00 checksum`.
///
/// Byte 14 is `01` ("send once" in the vendor's Windows tool) and bytes
/// 15–18 are a manual bit-timing field that python-can leaves at zero; this
/// codec writes those values and accepts any on input.
///
/// ```
/// use bowden_rig::usbcana::Settings;
/// use bowden_rig::Bitrate;
/// let bytes = Settings::new(Bitrate::Mbps1).encode();
/// assert_eq!(bytes[..5], [0xAA, 0x55, 0x12, 0x01, 0x01]);
/// assert_eq!(bytes[19], 0x15); // 0x12 + 0x01 + 0x01 + 0x01
/// assert_eq!(Settings::decode(&bytes), Ok(Settings::new(Bitrate::Mbps1)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Settings {
    /// The bus bitrate (byte 3).
    pub bitrate: Bitrate,
    /// Standard or extended identifiers (byte 4).
    pub frame_type: FrameType,
    /// The acceptance filter, bytes 5–8, as sent (python-can sends zeros).
    pub filter: [u8; 4],
    /// The acceptance mask, bytes 9–12, as sent (python-can sends zeros).
    pub mask: [u8; 4],
    /// The operating mode (byte 13).
    pub mode: Mode,
}

impl Settings {
    /// Standard identifiers, no filter, normal mode, at `bitrate`: what
    /// python-can sends by default.
    pub fn new(bitrate: Bitrate) -> Self {
        Self {
            bitrate,
            frame_type: FrameType::Standard,
            filter: [0; 4],
            mask: [0; 4],
            mode: Mode::Normal,
        }
    }

    /// The 20 bytes, checksum included.
    pub fn encode(&self) -> [u8; FIXED_LEN] {
        let [f0, f1, f2, f3] = self.filter;
        let [m0, m1, m2, m3] = self.mask;
        let frame_type = match self.frame_type {
            FrameType::Standard => 1,
            FrameType::Extended => 2,
        };
        let mut p = [
            START,
            FIXED,
            SETTINGS_CODE,
            self.bitrate.usbcana_code(),
            frame_type,
            f0,
            f1,
            f2,
            f3,
            m0,
            m1,
            m2,
            m3,
            self.mode.code(),
            0x01,
            0,
            0,
            0,
            0,
            0,
        ];
        p[FIXED_LEN - 1] = checksum(&p);
        p
    }

    /// Reads a settings packet whose start, type code and checksum the
    /// caller has already checked.
    pub fn decode(p: &[u8; FIXED_LEN]) -> Result<Self, UsbCanAError> {
        let [_, _, _, speed, frame_type, f0, f1, f2, f3, m0, m1, m2, m3, mode, ..] = *p;
        let bitrate = Bitrate::from_usbcana_code(speed).ok_or(UsbCanAError::BadSettings(speed))?;
        let frame_type = match frame_type {
            1 => FrameType::Standard,
            2 => FrameType::Extended,
            other => return Err(UsbCanAError::BadSettings(other)),
        };
        let mode = Mode::from_code(mode).ok_or(UsbCanAError::BadSettings(mode))?;
        Ok(Self {
            bitrate,
            frame_type,
            filter: [f0, f1, f2, f3],
            mask: [m0, m1, m2, m3],
            mode,
        })
    }
}
