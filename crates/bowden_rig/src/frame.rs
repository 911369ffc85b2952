//! CAN 2.0 frames: validated identifiers and at most eight data bytes, in
//! the style of `embedded-can` (`StandardId::new(raw) -> Option<Self>`).

use core::fmt;

/// An 11-bit standard identifier, 0x000–0x7FF.
///
/// ```
/// use bowden_rig::StandardId;
/// assert_eq!(StandardId::new(0x141).map(StandardId::as_raw), Some(0x141));
/// assert!(StandardId::new(0x800).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StandardId(u16);

impl StandardId {
    /// The largest standard identifier.
    pub const MAX: Self = Self(0x7FF);

    /// The identifier `raw`, if it fits in 11 bits.
    pub const fn new(raw: u16) -> Option<Self> {
        if raw <= Self::MAX.0 {
            Some(Self(raw))
        } else {
            None
        }
    }

    /// The raw 11-bit value.
    pub const fn as_raw(self) -> u16 {
        self.0
    }
}

/// A 29-bit extended identifier, 0–0x1FFF_FFFF.
///
/// ```
/// use bowden_rig::ExtendedId;
/// assert!(ExtendedId::new(0x1FFF_FFFF).is_some());
/// assert!(ExtendedId::new(0x2000_0000).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ExtendedId(u32);

impl ExtendedId {
    /// The largest extended identifier.
    pub const MAX: Self = Self(0x1FFF_FFFF);

    /// The identifier `raw`, if it fits in 29 bits.
    pub const fn new(raw: u32) -> Option<Self> {
        if raw <= Self::MAX.0 {
            Some(Self(raw))
        } else {
            None
        }
    }

    /// The raw 29-bit value.
    pub const fn as_raw(self) -> u32 {
        self.0
    }
}

/// A standard or an extended identifier.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Id {
    /// 11 bits.
    Standard(StandardId),
    /// 29 bits.
    Extended(ExtendedId),
}

impl Id {
    /// The identifier `raw` of the given width, if it fits (11 or 29 bits).
    ///
    /// ```
    /// use bowden_rig::Id;
    /// assert!(Id::new(0x141, false).is_some());
    /// assert!(Id::new(0x800, false).is_none());
    /// assert!(Id::new(0x800, true).is_some());
    /// ```
    pub fn new(raw: u32, extended: bool) -> Option<Self> {
        if extended {
            ExtendedId::new(raw).map(Self::Extended)
        } else {
            u16::try_from(raw)
                .ok()
                .and_then(StandardId::new)
                .map(Self::Standard)
        }
    }

    /// The raw value, whichever width.
    pub const fn as_raw(self) -> u32 {
        match self {
            Self::Standard(id) => id.0 as u32,
            Self::Extended(id) => id.0,
        }
    }
}

impl From<StandardId> for Id {
    fn from(id: StandardId) -> Self {
        Self::Standard(id)
    }
}

impl From<ExtendedId> for Id {
    fn from(id: ExtendedId) -> Self {
        Self::Extended(id)
    }
}

/// One classic CAN frame: an identifier, a data-or-remote flag and a DLC of
/// 0–8 (for a data frame, the number of data bytes).
///
/// Its `Display` is the `candump` form: three hex digits for a standard id,
/// eight for an extended one, `#`, then the data (or `R` and the DLC for a
/// remote frame).
///
/// ```
/// use bowden_rig::{CanFrame, StandardId};
/// let id = StandardId::new(0x141).unwrap();
/// let frame = CanFrame::new(id, &[0xA1, 0, 0, 0, 0x32, 0, 0, 0]).unwrap();
/// assert_eq!(frame.to_string(), "141#A100000032000000");
/// assert_eq!(frame.data()[4], 0x32);
/// assert!(CanFrame::new(id, &[0; 9]).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct CanFrame {
    id: Id,
    remote: bool,
    dlc: u8,
    data: [u8; 8],
}

impl CanFrame {
    /// The most data bytes a classic frame carries.
    pub const MAX_DATA: usize = 8;

    /// A data frame, if `data` has at most eight bytes.
    pub fn new(id: impl Into<Id>, data: &[u8]) -> Option<Self> {
        let dlc = u8::try_from(data.len())
            .ok()
            .filter(|&n| usize::from(n) <= Self::MAX_DATA)?;
        let mut bytes = [0; 8];
        bytes.get_mut(..data.len())?.copy_from_slice(data);
        Some(Self {
            id: id.into(),
            remote: false,
            dlc,
            data: bytes,
        })
    }

    /// A data frame from an array of at most eight bytes, checked when it
    /// compiles.
    ///
    /// ```
    /// use bowden_rig::{CanFrame, StandardId};
    /// let f = CanFrame::from_array(StandardId::new(0x141).unwrap(), [0x9C, 0, 0, 0, 0, 0, 0, 0]);
    /// assert_eq!(f.dlc(), 8);
    /// ```
    pub fn from_array<const N: usize>(id: impl Into<Id>, data: [u8; N]) -> Self {
        const {
            assert!(
                N <= CanFrame::MAX_DATA,
                "a classic CAN frame holds at most 8 bytes"
            )
        };
        let mut bytes = [0; 8];
        for (to, from) in bytes.iter_mut().zip(data) {
            *to = from;
        }
        Self {
            id: id.into(),
            remote: false,
            // N ≤ 8, checked above.
            dlc: N as u8,
            data: bytes,
        }
    }

    /// A remote (RTR) frame requesting `dlc` bytes, if `dlc` ≤ 8.
    pub fn new_remote(id: impl Into<Id>, dlc: usize) -> Option<Self> {
        let dlc = u8::try_from(dlc)
            .ok()
            .filter(|&n| usize::from(n) <= Self::MAX_DATA)?;
        Some(Self {
            id: id.into(),
            remote: true,
            dlc,
            data: [0; 8],
        })
    }

    /// The identifier.
    pub const fn id(&self) -> Id {
        self.id
    }

    /// The identifier if it is a standard one.
    pub const fn standard_id(&self) -> Option<StandardId> {
        match self.id {
            Id::Standard(id) => Some(id),
            Id::Extended(_) => None,
        }
    }

    /// True for a 29-bit identifier.
    pub const fn is_extended(&self) -> bool {
        matches!(self.id, Id::Extended(_))
    }

    /// True for a remote (RTR) frame.
    pub const fn is_remote(&self) -> bool {
        self.remote
    }

    /// The data length code, 0–8.
    pub fn dlc(&self) -> usize {
        usize::from(self.dlc)
    }

    /// The data bytes; empty for a remote frame.
    pub fn data(&self) -> &[u8] {
        if self.remote {
            return &[];
        }
        self.data.get(..self.dlc()).unwrap_or(&[])
    }
}

impl fmt::Display for CanFrame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.id {
            Id::Standard(id) => write!(f, "{:03X}#", id.0)?,
            Id::Extended(id) => write!(f, "{:08X}#", id.0)?,
        }
        if self.remote {
            f.write_str("R")?;
            if self.dlc > 0 {
                write!(f, "{}", self.dlc)?;
            }
            return Ok(());
        }
        for b in self.data() {
            write!(f, "{b:02X}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn display_matches_candump() {
        let ext = ExtendedId::new(0xABCD).unwrap();
        assert_eq!(CanFrame::new(ext, &[]).unwrap().to_string(), "0000ABCD#");
        let std = StandardId::new(0x7).unwrap();
        assert_eq!(CanFrame::new_remote(std, 3).unwrap().to_string(), "007#R3");
        assert_eq!(CanFrame::new_remote(std, 0).unwrap().to_string(), "007#R");
        assert!(CanFrame::new_remote(std, 9).is_none());
        assert!(CanFrame::new_remote(std, 3).unwrap().data().is_empty());
    }
}
