//! The LK commands and replies, byte for byte as the V2.36 protocol text
//! (`../shared/reference/lk-can-protocol-v2.36.txt`) lays them out.

use bowden_rig::lk::{
    ErrorFlags, IqControl, LkCommand, LkError, LkReply, MotorId, MotorState, MultiTurnAngle,
    ReplyIdBase, State1, State2,
};
use bowden_rig::{CanFrame, ExtendedId, StandardId};

fn m(id: u8) -> MotorId {
    MotorId::new(id).unwrap()
}

fn frame(id: u16, data: [u8; 8]) -> CanFrame {
    CanFrame::from_array(StandardId::new(id).unwrap(), data)
}

/// "命令报文标识符：0x140 + ID(1~32)"; DATA[0] the command byte, the rest
/// 0x00 (NULL) unless the command has a payload.
#[test]
fn commands_are_the_documented_frames() {
    let iq = |raw| LkCommand::Torque(IqControl::new(raw).unwrap());
    let cases: &[(u8, LkCommand, &str)] = &[
        // §10: iqControl in DATA[4] (low) and DATA[5] (high).
        (1, iq(50), "141#A100000032000000"),
        (1, iq(-50), "141#A1000000CEFF0000"),
        (1, iq(2048), "141#A100000000080000"),
        (1, iq(-2048), "141#A100000000F80000"),
        (2, iq(0), "142#A100000000000000"),
        (1, LkCommand::ReadState2, "141#9C00000000000000"),
        (1, LkCommand::ReadMultiTurnAngle, "141#9200000000000000"),
        (1, LkCommand::ReadState1, "141#9A00000000000000"),
        (1, LkCommand::ClearErrors, "141#9B00000000000000"),
        (1, LkCommand::MotorOff, "141#8000000000000000"),
        (1, LkCommand::MotorStop, "141#8100000000000000"),
        (32, LkCommand::MotorRun, "160#8800000000000000"),
    ];
    for (id, command, text) in cases {
        let f = command.to_frame(m(*id));
        assert_eq!(f.to_string(), *text, "{command:?}");
        assert_eq!(f.dlc(), 8);
        assert_eq!(LkCommand::from_frame(&f), Ok((m(*id), *command)));
    }
}

#[test]
fn iq_control_is_limited_to_full_scale() {
    assert!(IqControl::new(2049).is_none());
    assert!(IqControl::new(-2049).is_none());
    // A frame carrying 2049 (0x0801) is refused, as a motor would not read it.
    let f = frame(0x141, [0xA1, 0, 0, 0, 0x01, 0x08, 0, 0]);
    assert_eq!(LkCommand::from_frame(&f), Err(LkError::IqOutOfRange(2049)));
    assert_eq!(IqControl::saturating(i32::MAX).get(), 2048);
}

/// §3: DATA[1] temperature int8, DATA[2..4] iq int16, DATA[4..6] speed
/// int16, DATA[6..8] encoder uint16; 0xA1 replies in the same layout.
#[test]
fn state2_and_torque_replies_decode() {
    let cases: &[([u8; 8], LkReply)] = &[
        (
            [0x9C, 0x1E, 0x32, 0x00, 0x68, 0x01, 0xFF, 0xFF],
            LkReply::State2(State2 {
                temperature_c: 30,
                iq_raw: 50,
                speed_dps: 360,
                encoder: 65_535,
            }),
        ),
        (
            [0xA1, 0xF6, 0xCE, 0xFF, 0x98, 0xFE, 0x00, 0x80],
            LkReply::Torque(State2 {
                temperature_c: -10,
                iq_raw: -50,
                speed_dps: -360,
                encoder: 32_768,
            }),
        ),
    ];
    for (data, reply) in cases {
        for base in [0x180, 0x140] {
            let f = frame(base + 1, *data);
            assert_eq!(LkReply::from_frame(&f), Ok((m(1), *reply)), "{f}");
        }
        assert_eq!(reply.to_bytes(), *data);
    }
}

/// §1: DATA[1] temperature, DATA[2..4] voltage 0.01 V, DATA[4..6] current
/// 0.01 A, DATA[6] motorState (0x00 on, 0x10 off), DATA[7] errorState.
#[test]
fn state1_reply_and_its_error_flags_decode() {
    let f = frame(
        0x181,
        [0x9A, 0x2D, 0x60, 0x09, 0x2C, 0x01, 0x10, 0b0101_0001],
    );
    let (_, reply) = LkReply::from_frame(&f).unwrap();
    let LkReply::State1(s) = reply else {
        panic!("{reply:?}")
    };
    assert_eq!(s.temperature_c, 45);
    assert!((s.voltage_v() - 24.0).abs() < 1e-12);
    assert!((s.current_a() - 3.0).abs() < 1e-12);
    assert_eq!(s.motor_state, MotorState::Off);
    assert_eq!(s.errors.to_string(), "low voltage, over-current, stall");

    // The table's bits, one at a time.
    let bits = [
        (ErrorFlags::LOW_VOLTAGE, "low voltage"),
        (ErrorFlags::HIGH_VOLTAGE, "high voltage"),
        (
            ErrorFlags::DRIVER_OVER_TEMPERATURE,
            "driver over-temperature",
        ),
        (ErrorFlags::MOTOR_OVER_TEMPERATURE, "motor over-temperature"),
        (ErrorFlags::OVER_CURRENT, "over-current"),
        (ErrorFlags::SHORT_CIRCUIT, "short circuit"),
        (ErrorFlags::STALL, "stall"),
        (ErrorFlags::INPUT_TIMEOUT, "input-signal timeout"),
    ];
    for (bit, (flag, name)) in bits.into_iter().enumerate() {
        assert_eq!(flag.0, 1 << bit);
        let f = frame(0x181, [0x9A, 0, 0, 0, 0, 0, 0x00, 1 << bit]);
        let Ok((_, LkReply::State1(s))) = LkReply::from_frame(&f) else {
            panic!()
        };
        assert_eq!(s.errors, flag);
        assert_eq!(s.errors.to_string(), name);
        assert_eq!(s.motor_state, MotorState::On);
    }

    // §2: 0x9B answers in the same layout.
    let cleared = State1 {
        temperature_c: 30,
        voltage_10mv: 2400,
        current_10ma: 0,
        motor_state: MotorState::On,
        errors: ErrorFlags::NONE,
    };
    let f = LkReply::ErrorsCleared(cleared).to_frame(m(1), ReplyIdBase::V236);
    assert_eq!(f.to_string(), "181#9B1E600900000000");
}

/// §22: motorAngle int64, DATA[1..8] its low seven bytes, 0.01°/LSB.
#[test]
fn multi_turn_angle_sign_extends_bit_55() {
    let cases: &[([u8; 7], i64)] = &[
        ([0x10, 0x27, 0, 0, 0, 0, 0], 10_000),
        ([0xF0, 0xD8, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF], -10_000),
        ([0xFF; 7], -1),
        ([0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F], (1 << 55) - 1),
        ([0, 0, 0, 0, 0, 0, 0x80], -(1 << 55)),
    ];
    for (bytes, centideg) in cases {
        let [b1, b2, b3, b4, b5, b6, b7] = *bytes;
        let f = frame(0x141, [0x92, b1, b2, b3, b4, b5, b6, b7]);
        let reply = LkReply::MultiTurnAngle(MultiTurnAngle::new(*centideg).unwrap());
        assert_eq!(LkReply::from_frame(&f), Ok((m(1), reply)));
        assert_eq!(reply.to_bytes()[1..], bytes[..]);
    }
}

/// §5–§7: off, stop and run are echoed.
#[test]
fn echoes_decode_on_either_reply_id() {
    for (code, reply) in [
        (0x80, LkReply::MotorOff),
        (0x81, LkReply::MotorStop),
        (0x88, LkReply::MotorRun),
    ] {
        for id in [0x141, 0x181] {
            let f = frame(id, [code, 0, 0, 0, 0, 0, 0, 0]);
            assert_eq!(LkReply::from_frame(&f), Ok((m(1), reply)));
        }
    }
}

#[test]
fn frames_that_are_not_lk_are_refused() {
    let ext = CanFrame::new(ExtendedId::new(0x141).unwrap(), &[0x9C; 8]).unwrap();
    let short = CanFrame::new(StandardId::new(0x141).unwrap(), &[0x9C]).unwrap();
    let remote = CanFrame::new_remote(StandardId::new(0x141).unwrap(), 8).unwrap();
    let cases: &[(CanFrame, LkError)] = &[
        (ext, LkError::Extended),
        (short, LkError::BadLength(1)),
        (remote, LkError::Remote),
        (
            frame(0x140, [0x9C, 0, 0, 0, 0, 0, 0, 0]),
            LkError::NotAMotor(0x140),
        ),
        (
            frame(0x1A1, [0x9C, 0, 0, 0, 0, 0, 0, 0]),
            LkError::NotAMotor(0x1A1),
        ),
        (
            frame(0x181, [0xA2, 0, 0, 0, 0, 0, 0, 0]),
            LkError::UnknownCommand(0xA2),
        ),
    ];
    for (f, error) in cases {
        assert_eq!(LkReply::from_frame(f).err(), Some(*error), "{f}");
    }
    // A reply id is not a command id.
    assert_eq!(
        LkCommand::from_frame(&frame(0x181, [0x9C, 0, 0, 0, 0, 0, 0, 0])),
        Err(LkError::NotAMotor(0x181))
    );
}
