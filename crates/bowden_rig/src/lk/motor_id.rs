//! Motor IDs and the identifiers they use.

use crate::frame::StandardId;

/// A motor's ID on the bus, 1–32 (set with the LK tool or the DIP switch).
///
/// ```
/// use bowden_rig::lk::{MotorId, ReplyIdBase};
/// let m = MotorId::new(1).unwrap();
/// assert_eq!(m.command_id().as_raw(), 0x141);
/// assert_eq!(m.reply_id(ReplyIdBase::V236).as_raw(), 0x181);
/// assert!(MotorId::new(33).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct MotorId(u8);

impl Default for MotorId {
    /// ID 1.
    fn default() -> Self {
        Self(1)
    }
}

/// Where a motor's replies come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ReplyIdBase {
    /// `0x180 + ID`, as V2.36 specifies.
    #[default]
    V236,
    /// `0x140 + ID`, the command identifier, as V2.35 and most public
    /// drivers have it.
    SameAsCommand,
}

impl ReplyIdBase {
    /// The base added to the ID.
    pub const fn base(self) -> u16 {
        match self {
            Self::V236 => 0x180,
            Self::SameAsCommand => 0x140,
        }
    }
}

impl MotorId {
    /// The most motors one bus holds.
    pub const MAX: u8 = 32;

    /// The ID `raw`, if it is 1–32.
    pub const fn new(raw: u8) -> Option<Self> {
        if raw >= 1 && raw <= Self::MAX {
            Some(Self(raw))
        } else {
            None
        }
    }

    /// The raw ID.
    pub const fn get(self) -> u8 {
        self.0
    }

    /// `0x140 + ID`, where commands go.
    pub fn command_id(self) -> StandardId {
        // 0x140 + 32 is far below 0x7FF.
        StandardId::new(0x140 + u16::from(self.0)).unwrap_or(StandardId::MAX)
    }

    /// Where this motor's replies come from under `base`.
    pub fn reply_id(self, base: ReplyIdBase) -> StandardId {
        StandardId::new(base.base() + u16::from(self.0)).unwrap_or(StandardId::MAX)
    }

    /// The motor whose command identifier is `id`.
    pub fn from_command_id(id: StandardId) -> Option<Self> {
        Self::below(id, 0x140)
    }

    /// The motor a reply on `id` comes from, under either base.
    pub fn from_reply_id(id: StandardId) -> Option<Self> {
        Self::below(id, 0x180).or_else(|| Self::below(id, 0x140))
    }

    fn below(id: StandardId, base: u16) -> Option<Self> {
        let offset = id.as_raw().checked_sub(base)?;
        Self::new(u8::try_from(offset).ok()?)
    }
}
