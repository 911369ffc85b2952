//! A CAN frame in words, for the raw CAN console: what an LK command or
//! reply means, with its numbers in units (the MG4005E-i10's scale), or why
//! it is not one.

use alloc::format;
use alloc::string::String;

use super::{LkCommand, LkReply, MotorModel, MotorState};
use crate::frame::CanFrame;

/// What `frame` means on an LK bus: `motor 1 ← torque iqControl 512
/// (8.25 A, 1.60 N·m)`, `motor 1 → state 2: 31 °C, iq 1.24 A, 120 °/s,
/// encoder 40321`, or what it is when it is not an LK frame.
///
/// ```
/// use bowden_rig::lk::{describe, LkCommand, MotorId};
/// let m = MotorId::new(1).unwrap();
/// assert_eq!(describe(&LkCommand::MotorOff.to_frame(m)), "motor 1 ← motor off");
/// ```
pub fn describe(frame: &CanFrame) -> String {
    let model = MotorModel::MG4005E_I10;
    if let Ok((motor, command)) = LkCommand::from_frame(frame) {
        let m = motor.get();
        return match command {
            LkCommand::MotorOff => format!("motor {m} ← motor off"),
            LkCommand::MotorStop => format!("motor {m} ← motor stop"),
            LkCommand::MotorRun => format!("motor {m} ← motor run"),
            LkCommand::ReadMultiTurnAngle => format!("motor {m} ← read the multi-turn angle"),
            LkCommand::ReadState1 => format!("motor {m} ← read state 1"),
            LkCommand::ClearErrors => format!("motor {m} ← clear the error flags"),
            LkCommand::ReadState2 => format!("motor {m} ← read state 2"),
            LkCommand::Torque(iq) => {
                let raw = iq.get();
                format!(
                    "motor {m} ← torque iqControl {raw} ({:.2} A, {:.3} N·m at the output)",
                    model.iq_a(raw),
                    model.torque_nm(raw)
                )
            }
        };
    }
    if let Ok((motor, reply)) = LkReply::from_frame(frame) {
        let m = motor.get();
        let state2 = |what: &str, s: super::State2| {
            format!(
                "motor {m} → {what}: {} °C, iq {:.2} A ({:.3} N·m), {} °/s at the rotor, encoder {}",
                s.temperature_c,
                model.iq_a(s.iq_raw),
                model.torque_nm(s.iq_raw),
                s.speed_dps,
                s.encoder
            )
        };
        let state1 = |what: &str, s: super::State1| {
            let on = match s.motor_state {
                MotorState::On => String::from("on"),
                MotorState::Off => String::from("off"),
                MotorState::Other(raw) => format!("state 0x{raw:02X}"),
            };
            format!(
                "motor {m} → {what}: {} °C, {:.2} V, {:.2} A, {on}, errors: {}",
                s.temperature_c,
                s.voltage_v(),
                s.current_a(),
                s.errors
            )
        };
        return match reply {
            LkReply::MotorOff => format!("motor {m} → motor off, done"),
            LkReply::MotorStop => format!("motor {m} → motor stop, done"),
            LkReply::MotorRun => format!("motor {m} → motor run, done"),
            LkReply::MultiTurnAngle(a) => format!(
                "motor {m} → multi-turn angle {:.2}° at the rotor",
                a.centideg() as f64 / 100.0
            ),
            LkReply::State1(s) => state1("state 1", s),
            LkReply::ErrorsCleared(s) => state1("errors cleared", s),
            LkReply::State2(s) => state2("state 2", s),
            LkReply::Torque(s) => state2("torque reply", s),
        };
    }
    match LkCommand::from_frame(frame).and(LkReply::from_frame(frame).map(|_| ())) {
        Err(e) => format!("not an LK frame: {e}"),
        Ok(()) => String::from("not an LK frame"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lk::{IqControl, MotorId, ReplyIdBase, State2};

    #[test]
    fn a_torque_command_and_its_reply_read_in_units() {
        let m = MotorId::new(1).unwrap();
        let model = MotorModel::MG4005E_I10;
        let cmd = LkCommand::Torque(IqControl::new(512).unwrap()).to_frame(m);
        let text = describe(&cmd);
        assert!(
            text.starts_with("motor 1 ← torque iqControl 512 ("),
            "{text}"
        );
        assert!(
            text.contains(&format!("{:.3} N·m", model.torque_nm(512))),
            "{text}"
        );
        let reply = LkReply::Torque(State2 {
            temperature_c: 31,
            iq_raw: -100,
            speed_dps: 120,
            encoder: 40321,
        })
        .to_frame(m, ReplyIdBase::V236);
        let text = describe(&reply);
        assert!(
            text.starts_with("motor 1 → torque reply: 31 °C, iq -"),
            "{text}"
        );
        assert!(
            text.ends_with("120 °/s at the rotor, encoder 40321"),
            "{text}"
        );
    }

    #[test]
    fn a_frame_that_is_not_lk_says_why() {
        use crate::frame::StandardId;
        // 0x300 is neither a command (0x141–0x160) nor a reply id.
        let f = CanFrame::from_array(StandardId::new(0x300).unwrap(), [1, 2, 3]);
        let text = describe(&f);
        assert!(text.starts_with("not an LK frame: "), "{text}");
        // A command id with an unknown command byte.
        let f = CanFrame::from_array(StandardId::new(0x141).unwrap(), [0x55, 0, 0, 0, 0, 0, 0, 0]);
        let text = describe(&f);
        assert!(
            text.starts_with("not an LK frame: ") && text.len() > 18,
            "{text}"
        );
    }
}
