//! Host → motor commands.

use super::{LkError, MotorId, LK_DLC};
use crate::frame::CanFrame;

/// The torque-current setpoint of command 0xA1: −2048..=2048, which is
/// −33..33 A on an MG motor (V2.36 §10). The tool's "Max Torque Current" does
/// **not** limit it, so this crate clamps before it gets here.
///
/// ```
/// use bowden_rig::lk::IqControl;
/// assert_eq!(IqControl::new(2048).map(IqControl::get), Some(2048));
/// assert!(IqControl::new(2049).is_none());
/// assert_eq!(IqControl::saturating(-5000).get(), -2048);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct IqControl(i16);

impl IqControl {
    /// The largest magnitude, the protocol's full scale.
    pub const MAX: i16 = 2048;

    /// `raw`, if it is within ±2048.
    pub const fn new(raw: i16) -> Option<Self> {
        if raw >= -Self::MAX && raw <= Self::MAX {
            Some(Self(raw))
        } else {
            None
        }
    }

    /// `raw` clamped to ±2048.
    pub fn saturating(raw: i32) -> Self {
        // The clamp keeps it within i16.
        Self(raw.clamp(-i32::from(Self::MAX), i32::from(Self::MAX)) as i16)
    }

    /// The raw setpoint.
    pub const fn get(self) -> i16 {
        self.0
    }
}

/// A command this crate sends to (or, in the virtual rig, reads as) an LK
/// motor.
///
/// ```
/// use bowden_rig::lk::{LkCommand, MotorId};
/// let m = MotorId::new(1).unwrap();
/// let frame = LkCommand::MotorOff.to_frame(m);
/// assert_eq!(frame.to_string(), "141#8000000000000000");
/// assert_eq!(LkCommand::from_frame(&frame), Ok((m, LkCommand::MotorOff)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LkCommand {
    /// 0x80 (§5): on → off. Clears the turn count and the last command; the
    /// motor still replies but does not move.
    MotorOff,
    /// 0x81 (§7): stop, keeping the state; the next control command moves it.
    MotorStop,
    /// 0x88 (§6): off → on.
    MotorRun,
    /// 0x92 (§22): read the multi-turn angle.
    ReadMultiTurnAngle,
    /// 0x9A (§1): read temperature, voltage, current and the error flags.
    ReadState1,
    /// 0x9B (§2): clear the error flags (those still active stay set).
    ClearErrors,
    /// 0x9C (§3): read temperature, iq, speed and encoder.
    ReadState2,
    /// 0xA1 (§10): torque closed loop at iqControl.
    Torque(IqControl),
}

impl LkCommand {
    /// The command byte, `DATA[0]`.
    pub const fn code(&self) -> u8 {
        match self {
            Self::MotorOff => 0x80,
            Self::MotorStop => 0x81,
            Self::MotorRun => 0x88,
            Self::ReadMultiTurnAngle => 0x92,
            Self::ReadState1 => 0x9A,
            Self::ClearErrors => 0x9B,
            Self::ReadState2 => 0x9C,
            Self::Torque(_) => 0xA1,
        }
    }

    /// The eight data bytes.
    pub fn to_bytes(&self) -> [u8; LK_DLC] {
        let mut data = [0u8; LK_DLC];
        data[0] = self.code();
        if let Self::Torque(iq) = self {
            let [lo, hi] = iq.0.to_le_bytes();
            data[4] = lo;
            data[5] = hi;
        }
        data
    }

    /// The frame to `motor`, on `0x140 + ID`.
    pub fn to_frame(&self, motor: MotorId) -> CanFrame {
        CanFrame::from_array(motor.command_id(), self.to_bytes())
    }

    /// Reads a command frame, as the motor would. NULL bytes are not
    /// checked; an iqControl beyond ±2048 is an error.
    pub fn from_frame(frame: &CanFrame) -> Result<(MotorId, Self), LkError> {
        let data = check_shape(frame)?;
        let id = frame.standard_id().ok_or(LkError::Extended)?;
        let motor = MotorId::from_command_id(id).ok_or(LkError::NotAMotor(id.as_raw()))?;
        let command = match data[0] {
            0x80 => Self::MotorOff,
            0x81 => Self::MotorStop,
            0x88 => Self::MotorRun,
            0x92 => Self::ReadMultiTurnAngle,
            0x9A => Self::ReadState1,
            0x9B => Self::ClearErrors,
            0x9C => Self::ReadState2,
            0xA1 => {
                let raw = i16::from_le_bytes([data[4], data[5]]);
                Self::Torque(IqControl::new(raw).ok_or(LkError::IqOutOfRange(raw))?)
            }
            other => return Err(LkError::UnknownCommand(other)),
        };
        Ok((motor, command))
    }
}

/// The eight data bytes of a standard data frame with DLC 8.
pub(super) fn check_shape(frame: &CanFrame) -> Result<[u8; LK_DLC], LkError> {
    if frame.is_extended() {
        return Err(LkError::Extended);
    }
    if frame.is_remote() {
        return Err(LkError::Remote);
    }
    <[u8; LK_DLC]>::try_from(frame.data()).map_err(|_| LkError::BadLength(frame.dlc()))
}
