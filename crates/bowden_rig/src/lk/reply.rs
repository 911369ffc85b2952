//! Motor → host replies.

use super::command::check_shape;
use super::{LkError, MotorId, MultiTurnAngle, ReplyIdBase, State1, State2};
use crate::frame::CanFrame;

/// A reply from an LK motor, told apart by `DATA[0]`.
///
/// ```
/// use bowden_rig::lk::{LkReply, MotorId, ReplyIdBase, State2};
/// use bowden_rig::{CanFrame, StandardId};
/// // A 0x9C reply on 0x181: 30 °C, iq 100, 360 dps, encoder 0x1234.
/// let frame = CanFrame::new(StandardId::new(0x181).unwrap(),
///     &[0x9C, 30, 100, 0, 0x68, 0x01, 0x34, 0x12]).unwrap();
/// let (motor, reply) = LkReply::from_frame(&frame).unwrap();
/// assert_eq!(motor, MotorId::new(1).unwrap());
/// let state = State2 { temperature_c: 30, iq_raw: 100, speed_dps: 360, encoder: 0x1234 };
/// assert_eq!(reply, LkReply::State2(state));
/// assert_eq!(reply.to_frame(motor, ReplyIdBase::V236), frame);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LkReply {
    /// The echo of 0x80.
    MotorOff,
    /// The echo of 0x81.
    MotorStop,
    /// The echo of 0x88.
    MotorRun,
    /// 0x92: the multi-turn rotor angle.
    MultiTurnAngle(MultiTurnAngle),
    /// 0x9A: temperature, voltage, current, state and errors.
    State1(State1),
    /// 0x9B: as 0x9A, after clearing what could be cleared.
    ErrorsCleared(State1),
    /// 0x9C: temperature, iq, speed, encoder.
    State2(State2),
    /// 0xA1: the torque command's reply, in the 0x9C layout.
    Torque(State2),
}

impl LkReply {
    /// The command byte, `DATA[0]`.
    pub const fn code(&self) -> u8 {
        match self {
            Self::MotorOff => 0x80,
            Self::MotorStop => 0x81,
            Self::MotorRun => 0x88,
            Self::MultiTurnAngle(_) => 0x92,
            Self::State1(_) => 0x9A,
            Self::ErrorsCleared(_) => 0x9B,
            Self::State2(_) => 0x9C,
            Self::Torque(_) => 0xA1,
        }
    }

    /// The motor's state-2 fields, for the replies that carry them.
    pub const fn state2(&self) -> Option<State2> {
        match self {
            Self::State2(s) | Self::Torque(s) => Some(*s),
            _ => None,
        }
    }

    /// The eight data bytes.
    pub fn to_bytes(&self) -> [u8; 8] {
        let code = self.code();
        match self {
            Self::MotorOff | Self::MotorStop | Self::MotorRun => [code, 0, 0, 0, 0, 0, 0, 0],
            Self::MultiTurnAngle(a) => {
                let [b0, b1, b2, b3, b4, b5, b6] = a.to_bytes7();
                [code, b0, b1, b2, b3, b4, b5, b6]
            }
            Self::State1(s) | Self::ErrorsCleared(s) => s.to_bytes(code),
            Self::State2(s) | Self::Torque(s) => s.to_bytes(code),
        }
    }

    /// The reply frame from `motor`, on the identifier `base` chooses.
    pub fn to_frame(&self, motor: MotorId, base: ReplyIdBase) -> CanFrame {
        CanFrame::from_array(motor.reply_id(base), self.to_bytes())
    }

    /// Reads a reply on `0x180 + ID` or `0x140 + ID`.
    pub fn from_frame(frame: &CanFrame) -> Result<(MotorId, Self), LkError> {
        let data = check_shape(frame)?;
        let id = frame.standard_id().ok_or(LkError::Extended)?;
        let motor = MotorId::from_reply_id(id).ok_or(LkError::NotAMotor(id.as_raw()))?;
        let [code, b1, b2, b3, b4, b5, b6, b7] = data;
        let reply = match code {
            0x80 => Self::MotorOff,
            0x81 => Self::MotorStop,
            0x88 => Self::MotorRun,
            0x92 => Self::MultiTurnAngle(MultiTurnAngle::from_bytes7([b1, b2, b3, b4, b5, b6, b7])),
            0x9A => Self::State1(State1::from_bytes(data)),
            0x9B => Self::ErrorsCleared(State1::from_bytes(data)),
            0x9C => Self::State2(State2::from_bytes(data)),
            0xA1 => Self::Torque(State2::from_bytes(data)),
            other => return Err(LkError::UnknownCommand(other)),
        };
        Ok((motor, reply))
    }
}
