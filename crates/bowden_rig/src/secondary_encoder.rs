//! The secondary-encoder node: an optional board on the bus that reads the
//! secondary pulley (θs) and reports it, so the loop can close on θs as the
//! paper's rig does, rather than on the motor angle ÷ gear (θm).
//!
//! This frame is Bowden Lab's own definition (no standard exists):
//!
//! | Bytes | Field | Type |
//! |---|---|---|
//! | `DATA[0..4]` | counts: the accumulated secondary count since power-up | int32, LE |
//! | `DATA[4..6]` | sequence: +1 per frame, wrapping | uint16, LE |
//! | `DATA[6]` | flags: bit 0 [`SecondaryFlags::FAULT`] (reading invalid: no signal, magnet or cable fault); bits 1–7 reserved, sent 0, ignored | uint8 |
//! | `DATA[7]` | reserved, sent 0 (optional: DLC 7 is accepted) | – |
//!
//! It is a standard data frame on a configurable identifier (by default
//! [`SecondaryEncoderFrame::DEFAULT_ID`], clear of the LK ranges
//! 0x141–0x160, 0x181–0x1A0 and 0x280). Positive counts turn the same way
//! as the motor's positive angle. The node sends one frame per control
//! period (the virtual rig sends one after each motor reply).
//!
//! ```
//! use bowden_rig::secondary_encoder::{SecondaryEncoderFrame, SecondaryFlags};
//! use bowden_rig::StandardId;
//! let id = StandardId::new(SecondaryEncoderFrame::DEFAULT_ID).unwrap();
//! let f = SecondaryEncoderFrame { counts: -2, sequence: 7, flags: SecondaryFlags::default() };
//! let frame = f.to_frame(id);
//! assert_eq!(frame.to_string(), "300#FEFFFFFF07000000");
//! assert_eq!(SecondaryEncoderFrame::from_frame(&frame), Some(f));
//! ```

use crate::frame::{CanFrame, StandardId};

/// The flags byte of a secondary-encoder frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SecondaryFlags(pub u8);

impl SecondaryFlags {
    /// Bit 0: the reading is invalid.
    pub const FAULT: u8 = 1 << 0;

    /// True when the node reports its reading invalid.
    pub const fn is_fault(self) -> bool {
        self.0 & Self::FAULT != 0
    }
}

/// One reading of the secondary-encoder node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SecondaryEncoderFrame {
    /// Accumulated counts since the node powered up.
    pub counts: i32,
    /// +1 per frame, wrapping.
    pub sequence: u16,
    /// Status flags.
    pub flags: SecondaryFlags,
}

impl SecondaryEncoderFrame {
    /// The identifier the node uses unless configured otherwise.
    pub const DEFAULT_ID: u16 = 0x300;

    /// The frame on `id`, DLC 8.
    pub fn to_frame(&self, id: StandardId) -> CanFrame {
        let [c0, c1, c2, c3] = self.counts.to_le_bytes();
        let [s0, s1] = self.sequence.to_le_bytes();
        CanFrame::from_array(id, [c0, c1, c2, c3, s0, s1, self.flags.0, 0])
    }

    /// Reads a standard data frame with DLC 7 or 8; the caller checks the
    /// identifier.
    pub fn from_frame(frame: &CanFrame) -> Option<Self> {
        if frame.is_extended() || frame.is_remote() {
            return None;
        }
        let data = frame.data();
        if !(7..=8).contains(&data.len()) {
            return None;
        }
        let (Some(&[c0, c1, c2, c3]), Some(&[s0, s1]), Some(&flags)) =
            (data.get(0..4), data.get(4..6), data.get(6))
        else {
            return None;
        };
        let counts: [u8; 4] = [c0, c1, c2, c3];
        Some(Self {
            counts: i32::from_le_bytes(counts),
            sequence: u16::from_le_bytes([s0, s1]),
            flags: SecondaryFlags(flags),
        })
    }
}
