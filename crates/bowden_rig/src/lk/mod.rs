//! The LK-TECH ("瓴控") motor CAN protocol, V2.36, for the MG4005E-i10.
//!
//! Single-motor commands are standard data frames with DLC 8 on
//! `0x140 + ID` (ID 1–32); `DATA[0]` is the command byte and unused bytes are
//! 0x00. V2.36 says the motor replies on `0x180 + ID` within 0.25 ms; V2.35
//! and most public code reply on `0x140 + ID`. This module reads replies on
//! **both** and tells them apart by `DATA[0]` ([`LkReply::from_frame`]).
//!
//! | Command | Byte | Request | Reply |
//! |---|---|---|---|
//! | [`LkCommand::MotorOff`] | 0x80 | – | echo; clears the turn count and the last command |
//! | [`LkCommand::MotorStop`] | 0x81 | – | echo; stops, keeps the state |
//! | [`LkCommand::MotorRun`] | 0x88 | – | echo; off → on |
//! | [`LkCommand::ReadMultiTurnAngle`] | 0x92 | – | `DATA[1..8]` int64 in 7 bytes, 0.01°/LSB |
//! | [`LkCommand::ReadState1`] | 0x9A | – | [`State1`]: temperature, voltage, current, motorState, errorState |
//! | [`LkCommand::ClearErrors`] | 0x9B | – | as 0x9A |
//! | [`LkCommand::ReadState2`] | 0x9C | – | [`State2`]: temperature, iq, speed, encoder |
//! | [`LkCommand::Torque`] | 0xA1 | `DATA[4..6]` iqControl i16, −2048..2048 ↔ ±33 A (MG) | as 0x9C |
//!
//! Every quantity on the wire is **rotor side** (before the gearbox);
//! [`MotorModel`] converts to the output shaft.
//!
//! ```
//! use bowden_rig::lk::{IqControl, LkCommand, MotorId};
//! let frame = LkCommand::Torque(IqControl::new(50).unwrap()).to_frame(MotorId::new(1).unwrap());
//! assert_eq!(frame.to_string(), "141#A100000032000000");
//! ```
//!
//! Source: `../shared/reference/lk-can-protocol-v2.36.txt` (上海瓴控科技 电机
//! CAN 总线通讯协议 V2.36); section numbers below refer to it.

mod command;
mod describe;
mod encoder_unwrapper;
mod error;
mod motor_id;
mod motor_model;
mod reply;
mod state;

pub use command::{IqControl, LkCommand};
pub use describe::describe;
pub use encoder_unwrapper::EncoderUnwrapper;
pub use error::LkError;
pub use motor_id::{MotorId, ReplyIdBase};
pub use motor_model::MotorModel;
pub use reply::LkReply;
pub use state::{ErrorFlags, MotorState, MultiTurnAngle, State1, State2};

/// The DLC of every LK frame.
pub const LK_DLC: usize = 8;
