//! CAN bus bitrates and the codes each adapter uses for them.

use core::fmt;

/// A CAN bus bitrate. The LK motors run at 1 Mbit/s by default; single-motor
/// commands also work at 500k, 250k, 125k and 100k (LK protocol V2.36, "CAN
/// 总线参数").
///
/// ```
/// use bowden_rig::Bitrate;
/// assert_eq!(Bitrate::Mbps1.slcan_code(), Some(8)); // `S8`
/// assert_eq!(Bitrate::Mbps1.usbcana_code(), 0x01);
/// assert_eq!(Bitrate::from_bits_per_sec(500_000), Some(Bitrate::Kbps500));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Bitrate {
    /// 5 kbit/s (USB-CAN-A only).
    Kbps5,
    /// 10 kbit/s.
    Kbps10,
    /// 20 kbit/s.
    Kbps20,
    /// 50 kbit/s.
    Kbps50,
    /// 100 kbit/s.
    Kbps100,
    /// 125 kbit/s.
    Kbps125,
    /// 200 kbit/s (USB-CAN-A only).
    Kbps200,
    /// 250 kbit/s.
    Kbps250,
    /// 400 kbit/s (USB-CAN-A only).
    Kbps400,
    /// 500 kbit/s.
    Kbps500,
    /// 800 kbit/s. Lawicel's `S7`; CANable v1 firmware uses `S7` for 750k.
    Kbps800,
    /// 1 Mbit/s, the LK default.
    Mbps1,
}

impl Bitrate {
    /// Every bitrate, slowest first.
    pub const ALL: [Bitrate; 12] = [
        Self::Kbps5,
        Self::Kbps10,
        Self::Kbps20,
        Self::Kbps50,
        Self::Kbps100,
        Self::Kbps125,
        Self::Kbps200,
        Self::Kbps250,
        Self::Kbps400,
        Self::Kbps500,
        Self::Kbps800,
        Self::Mbps1,
    ];

    /// The rate in bit/s.
    pub const fn bits_per_sec(self) -> u32 {
        match self {
            Self::Kbps5 => 5_000,
            Self::Kbps10 => 10_000,
            Self::Kbps20 => 20_000,
            Self::Kbps50 => 50_000,
            Self::Kbps100 => 100_000,
            Self::Kbps125 => 125_000,
            Self::Kbps200 => 200_000,
            Self::Kbps250 => 250_000,
            Self::Kbps400 => 400_000,
            Self::Kbps500 => 500_000,
            Self::Kbps800 => 800_000,
            Self::Mbps1 => 1_000_000,
        }
    }

    /// The bitrate of exactly `bits_per_sec`, if it is one of these.
    pub fn from_bits_per_sec(bits_per_sec: u32) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|b| b.bits_per_sec() == bits_per_sec)
    }

    /// The digit n of the SLCAN `Sn` command: `S0` = 10k … `S8` = 1M
    /// (Lawicel/CANHacker). 5k, 200k and 400k have none.
    pub const fn slcan_code(self) -> Option<u8> {
        match self {
            Self::Kbps10 => Some(0),
            Self::Kbps20 => Some(1),
            Self::Kbps50 => Some(2),
            Self::Kbps100 => Some(3),
            Self::Kbps125 => Some(4),
            Self::Kbps250 => Some(5),
            Self::Kbps500 => Some(6),
            Self::Kbps800 => Some(7),
            Self::Mbps1 => Some(8),
            Self::Kbps5 | Self::Kbps200 | Self::Kbps400 => None,
        }
    }

    /// The bitrate of the SLCAN digit `code` (0–8).
    pub fn from_slcan_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.slcan_code() == Some(code))
    }

    /// The USB-CAN-A settings-frame speed code: 1M = 0x01, 800k = 0x02,
    /// 500k = 0x03, 400k = 0x04, 250k = 0x05, 200k = 0x06, 125k = 0x07,
    /// 100k = 0x08, 50k = 0x09, 20k = 0x0A, 10k = 0x0B, 5k = 0x0C
    /// (python-can 4.6.1 `seeedstudio.py`, `SeeedBus.BITRATE`).
    pub const fn usbcana_code(self) -> u8 {
        match self {
            Self::Mbps1 => 0x01,
            Self::Kbps800 => 0x02,
            Self::Kbps500 => 0x03,
            Self::Kbps400 => 0x04,
            Self::Kbps250 => 0x05,
            Self::Kbps200 => 0x06,
            Self::Kbps125 => 0x07,
            Self::Kbps100 => 0x08,
            Self::Kbps50 => 0x09,
            Self::Kbps20 => 0x0A,
            Self::Kbps10 => 0x0B,
            Self::Kbps5 => 0x0C,
        }
    }

    /// The bitrate of the USB-CAN-A speed code `code`.
    pub fn from_usbcana_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.usbcana_code() == code)
    }
}

impl fmt::Display for Bitrate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.bits_per_sec() {
            1_000_000 => f.write_str("1 Mbit/s"),
            b => write!(f, "{} kbit/s", b / 1000),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for b in Bitrate::ALL {
            assert_eq!(Bitrate::from_usbcana_code(b.usbcana_code()), Some(b));
            assert_eq!(Bitrate::from_bits_per_sec(b.bits_per_sec()), Some(b));
            if let Some(c) = b.slcan_code() {
                assert_eq!(Bitrate::from_slcan_code(c), Some(b));
            }
        }
        assert_eq!(Bitrate::from_slcan_code(9), None);
    }
}
