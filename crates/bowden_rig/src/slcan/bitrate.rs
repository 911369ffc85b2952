//! The bitrates SLCAN's `Sn` command can select.

use core::fmt;

use crate::bitrate::Bitrate;

/// A [`Bitrate`] that has an `Sn` code (all but 5k, 200k and 400k).
///
/// ```
/// use bowden_rig::slcan::SlcanBitrate;
/// use bowden_rig::Bitrate;
/// let s8 = SlcanBitrate::new(Bitrate::Mbps1).unwrap();
/// assert_eq!(s8.code(), 8);
/// assert!(SlcanBitrate::new(Bitrate::Kbps400).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SlcanBitrate(Bitrate);

impl SlcanBitrate {
    /// `bitrate`, if SLCAN can select it.
    pub fn new(bitrate: Bitrate) -> Option<Self> {
        bitrate.slcan_code().map(|_| Self(bitrate))
    }

    /// The bitrate of `Sn` for the digit `code`.
    pub fn from_code(code: u8) -> Option<Self> {
        Bitrate::from_slcan_code(code).map(Self)
    }

    /// The digit n of `Sn`.
    pub fn code(self) -> u8 {
        // `new` and `from_code` admit only bitrates with a code.
        self.0.slcan_code().unwrap_or(8)
    }

    /// The bitrate.
    pub fn bitrate(self) -> Bitrate {
        self.0
    }
}

impl TryFrom<Bitrate> for SlcanBitrate {
    type Error = Bitrate;

    /// Fails with the bitrate itself when SLCAN has no code for it.
    fn try_from(bitrate: Bitrate) -> Result<Self, Bitrate> {
        Self::new(bitrate).ok_or(bitrate)
    }
}

impl fmt::Display for SlcanBitrate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "S{} ({})", self.code(), self.0)
    }
}
