//! The virtual rig answers as an SLCAN or USB-CAN-A adapter with an LK MG
//! motor behind it would, per V2.36: off, stop and run, torque only while on,
//! the state replies, the multi-turn angle, error flags, and the faults.

mod common;

use bowden_core::Scenario;
use bowden_rig::lk::{ErrorFlags, IqControl, LkCommand, LkReply, MotorState};
use bowden_rig::slcan::{AdapterEvent, HostCommand, SlcanAdapterDecoder};
use bowden_rig::usbcana::{Mode, Settings, UsbCanADecoder, UsbCanAMessage};
use bowden_rig::{AdapterKind, Bitrate, CanFrame, VirtualRig, VirtualRigConfig};
use common::{command_bytes, motor};

fn rig(adapter: AdapterKind) -> VirtualRig {
    VirtualRig::new(
        &Scenario::default(),
        VirtualRigConfig {
            adapter,
            ..VirtualRigConfig::default()
        },
    )
}

fn open(rig: &mut VirtualRig, adapter: AdapterKind) {
    let bytes = match adapter {
        AdapterKind::Slcan => b"C\rS8\rO\r".to_vec(),
        AdapterKind::UsbCanA => Settings::new(Bitrate::Mbps1).encode().to_vec(),
        AdapterKind::GsUsb => {
            common::configure_gsusb(rig, 0.0).unwrap();
            Vec::new()
        }
    };
    rig.receive(&bytes, 0.0);
    rig.poll_output();
    assert!(rig.is_adapter_open());
}

/// Sends `command` at `now` and returns the motor's replies.
fn ask(rig: &mut VirtualRig, adapter: AdapterKind, command: LkCommand, now: f64) -> Vec<LkReply> {
    rig.receive(&command_bytes(adapter, command), now);
    let bytes = rig.poll_output().unwrap_or_default();
    frames(adapter, &bytes)
        .iter()
        .filter_map(|f| LkReply::from_frame(f).ok().map(|(_, r)| r))
        .collect()
}

fn frames(adapter: AdapterKind, bytes: &[u8]) -> Vec<CanFrame> {
    match adapter {
        AdapterKind::Slcan => SlcanAdapterDecoder::new()
            .decode(bytes)
            .into_iter()
            .filter_map(|e| match e {
                Ok(AdapterEvent::Frame { frame, .. }) => Some(frame),
                _ => None,
            })
            .collect(),
        AdapterKind::UsbCanA => UsbCanADecoder::new()
            .decode(bytes)
            .into_iter()
            .filter_map(|e| match e {
                Ok(UsbCanAMessage::Frame(f)) => Some(f),
                _ => None,
            })
            .collect(),
        AdapterKind::GsUsb => bytes
            .chunks(bowden_rig::gsusb::HOST_FRAME_LEN)
            .filter_map(|hf| {
                let hf = bowden_rig::gsusb::HostFrame::decode(hf).ok()?;
                hf.is_received().then(|| hf.to_frame().ok()).flatten()
            })
            .collect(),
    }
}

fn torque(raw: i16) -> LkCommand {
    LkCommand::Torque(IqControl::new(raw).unwrap())
}

#[test]
fn python_can_open_sequence_is_acknowledged_line_by_line() {
    let mut r = rig(AdapterKind::Slcan);
    r.receive(b"C\rS8\r\rO\rO\r", 0.0);
    assert_eq!(r.poll_output().unwrap(), b"\r\r\r\r\r");
    assert!(r.is_adapter_open());
    r.receive(b"t1418A100000064000000\r", 0.0);
    let out = r.poll_output().unwrap();
    assert!(
        out.starts_with(b"z\rt1818A1"),
        "{:?}",
        String::from_utf8_lossy(&out)
    );
}

#[test]
fn slcan_adapter_rules() {
    let mut r = rig(AdapterKind::Slcan);
    // Closed: a frame is refused; O before any Sn is refused.
    r.receive(b"t14189C00000000000000\rO\r", 0.0);
    assert_eq!(r.poll_output().unwrap(), b"\x07\x07");
    // Z1 while closed, then open: frames carry a millisecond timestamp.
    r.receive(b"Z1\rS8\rO\rS6\rV\rF\rhello\r", 0.0);
    assert_eq!(r.poll_output().unwrap(), b"\r\r\r\x07V1013\rF00\r\x07");
    r.receive(
        &HostCommand::Transmit(LkCommand::ReadState2.to_frame(motor())).encode(),
        61.234,
    );
    let out = r.poll_output().unwrap();
    let events = SlcanAdapterDecoder::new().decode(&out);
    assert!(matches!(
        events[1],
        Ok(AdapterEvent::Frame {
            timestamp_ms: Some(1234),
            ..
        })
    ));
    // Listen-only refuses to transmit.
    r.receive(b"C\rL\rt14189C00000000000000\r", 0.0);
    assert_eq!(r.poll_output().unwrap(), b"\r\r\x07");
}

#[test]
fn slcan_refuses_a_mode_change_while_open_and_keeps_the_channel() {
    let mut r = rig(AdapterKind::Slcan);
    open(&mut r, AdapterKind::Slcan);
    // L while open (normal): BEL, and the channel still transmits.
    r.receive(b"L\r", 0.0);
    assert_eq!(r.poll_output().unwrap(), b"\x07");
    assert!(r.is_adapter_open());
    let replies = ask(&mut r, AdapterKind::Slcan, LkCommand::ReadState2, 0.0);
    assert_eq!(replies.len(), 1, "still normal mode: the motor answers");
    // The same mode again is acknowledged, as python-can's open sequence needs.
    r.receive(b"O\r", 0.0);
    assert_eq!(r.poll_output().unwrap(), b"\r");
    // Closed, then listen-only; O while listening is refused too.
    r.receive(b"C\rL\rO\r", 0.0);
    assert_eq!(r.poll_output().unwrap(), b"\r\r\x07");
    r.receive(b"t14189C00000000000000\r", 0.0);
    assert_eq!(r.poll_output().unwrap(), b"\x07", "still listen-only");
}

#[test]
fn a_wrong_bitrate_loses_every_frame() {
    let mut r = rig(AdapterKind::Slcan);
    r.receive(b"S6\rO\r", 0.0);
    r.poll_output();
    assert!(!r.is_adapter_open());
    r.receive(
        &command_bytes(AdapterKind::Slcan, LkCommand::ReadState2),
        0.0,
    );
    // The adapter queues it, but no motor at 500k answers.
    assert_eq!(r.poll_output().unwrap(), b"z\r");
}

#[test]
fn usbcana_answers_only_with_frames_and_status() {
    let mut r = rig(AdapterKind::UsbCanA);
    // Before the settings packet nothing passes.
    assert!(ask(&mut r, AdapterKind::UsbCanA, LkCommand::ReadState2, 0.0).is_empty());
    open(&mut r, AdapterKind::UsbCanA);
    assert_eq!(
        ask(&mut r, AdapterKind::UsbCanA, LkCommand::ReadState2, 0.0).len(),
        1
    );
    let status = UsbCanAMessage::Status {
        rx_errors: 0,
        tx_errors: 0,
    };
    r.receive(&status.encode(), 0.0);
    assert_eq!(r.poll_output().unwrap(), status.encode());
    // Loopback: the frame comes straight back and the motor never sees it.
    let loopback = Settings {
        mode: Mode::Loopback,
        ..Settings::new(Bitrate::Mbps1)
    };
    r.receive(&loopback.encode(), 0.0);
    let run = command_bytes(AdapterKind::UsbCanA, LkCommand::MotorOff);
    r.receive(&run, 0.0);
    assert_eq!(r.poll_output().unwrap(), run);
    assert!(r.is_motor_on());
}

#[test]
fn the_motors_input_timeout_drops_the_torque_and_latches_bit_7_until_cleared() {
    for adapter in [AdapterKind::Slcan, AdapterKind::UsbCanA, AdapterKind::GsUsb] {
        let mut r = rig(adapter);
        open(&mut r, adapter);
        ask(&mut r, adapter, torque(100), 1.0);
        assert!(r.torque_nm() > 0.9);
        // Commands keep coming every 40 ms: under the 50 ms timeout.
        for k in 1..=5 {
            ask(&mut r, adapter, torque(100), 1.0 + 0.04 * f64::from(k));
        }
        assert!(r.errors().is_empty());
        assert!(r.torque_nm() > 0.9);
        // The host dies: 50 ms after its last command the torque is gone.
        r.advance(1.2 + 0.049);
        assert!(r.torque_nm() > 0.9);
        r.advance(1.2 + 0.0502);
        assert_eq!(r.torque_nm(), 0.0);
        assert!(r.errors().contains(ErrorFlags::INPUT_TIMEOUT));
        // Commands alone do not bring it back; 0x9B does.
        ask(&mut r, adapter, torque(100), 1.3);
        assert_eq!(r.torque_nm(), 0.0);
        let replies = ask(&mut r, adapter, LkCommand::ReadState1, 1.3);
        assert!(
            matches!(replies[..], [LkReply::State1(s)] if s.errors == ErrorFlags::INPUT_TIMEOUT)
        );
        ask(&mut r, adapter, LkCommand::ClearErrors, 1.31);
        ask(&mut r, adapter, torque(100), 1.32);
        assert!(r.torque_nm() > 0.9);
    }
}

#[test]
fn torque_acts_only_while_the_motor_is_on() {
    for adapter in [AdapterKind::Slcan, AdapterKind::UsbCanA, AdapterKind::GsUsb] {
        let mut r = rig(adapter);
        open(&mut r, adapter);
        // On at power-up (V2.36 §5): torque acts.
        assert!(r.is_motor_on());
        let replies = ask(&mut r, adapter, torque(100), 0.0);
        let Some(LkReply::Torque(s)) = replies.first() else {
            panic!("{replies:?}")
        };
        assert_eq!(s.iq_raw, 100);
        assert!(r.torque_nm() > 0.9);
        // Off: echoed, torque 0, and a torque command is answered but ignored.
        assert_eq!(
            ask(&mut r, adapter, LkCommand::MotorOff, 0.01),
            [LkReply::MotorOff]
        );
        assert_eq!(r.torque_nm(), 0.0);
        let replies = ask(&mut r, adapter, torque(100), 0.02);
        assert!(matches!(replies[..], [LkReply::Torque(s)] if s.iq_raw == 0));
        assert_eq!(r.torque_nm(), 0.0);
        let replies = ask(&mut r, adapter, LkCommand::ReadState1, 0.02);
        assert!(matches!(replies[..], [LkReply::State1(s)] if s.motor_state == MotorState::Off));
        // Run: the next torque command acts.
        assert_eq!(
            ask(&mut r, adapter, LkCommand::MotorRun, 0.03),
            [LkReply::MotorRun]
        );
        ask(&mut r, adapter, torque(-50), 0.03);
        assert!(r.torque_nm() < -0.4);
        // Stop: torque 0 but still on.
        assert_eq!(
            ask(&mut r, adapter, LkCommand::MotorStop, 0.04),
            [LkReply::MotorStop]
        );
        assert_eq!(r.torque_nm(), 0.0);
        assert!(r.is_motor_on());
    }
}

#[test]
fn state_replies_report_the_plant() {
    let adapter = AdapterKind::Slcan;
    let mut r = rig(adapter);
    open(&mut r, adapter);
    ask(&mut r, adapter, torque(200), 0.0);
    let replies = ask(&mut r, adapter, LkCommand::ReadState2, 0.05);
    let Some(LkReply::State2(s)) = replies.first() else {
        panic!()
    };
    let gear = 10.0;
    // Rotor side: the encoder counts 65 536 per rotor turn, the speed dps.
    let rotor_turns = r.motor_angle_rad() * gear / (2.0 * std::f64::consts::PI);
    assert_eq!(
        i64::from(s.encoder),
        (rotor_turns * 65_536.0).floor() as i64 % 65_536
    );
    assert!(s.speed_dps > 0);
    assert_eq!(s.iq_raw, 200);
    assert_eq!(s.temperature_c, 30);
    let replies = ask(&mut r, adapter, LkCommand::ReadState1, 0.05);
    let Some(LkReply::State1(s1)) = replies.first() else {
        panic!()
    };
    assert_eq!(s1.voltage_10mv, 2400);
    assert!(s1.current_10ma > 0);
    assert_eq!(s1.errors, ErrorFlags::NONE);
}

#[test]
fn the_multi_turn_angle_counts_and_motor_off_clears_the_turns() {
    let adapter = AdapterKind::Slcan;
    let mut r = rig(adapter);
    open(&mut r, adapter);
    ask(&mut r, adapter, torque(300), 0.0);
    let replies = ask(&mut r, adapter, LkCommand::ReadMultiTurnAngle, 0.3);
    let Some(LkReply::MultiTurnAngle(a)) = replies.first() else {
        panic!()
    };
    let rotor_centideg = (r.motor_angle_rad() * 10.0).to_degrees() * 100.0;
    assert!(
        rotor_centideg > 36_000.0,
        "more than a rotor turn: {rotor_centideg}"
    );
    assert!((a.centideg() as f64 - rotor_centideg).abs() <= 0.5);
    ask(&mut r, adapter, LkCommand::MotorOff, 0.3);
    let replies = ask(&mut r, adapter, LkCommand::ReadMultiTurnAngle, 0.3);
    let Some(LkReply::MultiTurnAngle(b)) = replies.first() else {
        panic!()
    };
    assert!((0..36_000).contains(&b.centideg()), "{}", b.centideg());
}

#[test]
fn injected_errors_cut_the_torque_until_cleared() {
    let adapter = AdapterKind::Slcan;
    let mut r = rig(adapter);
    open(&mut r, adapter);
    ask(&mut r, adapter, torque(100), 0.0);
    r.raise_errors(ErrorFlags::STALL);
    assert_eq!(r.torque_nm(), 0.0);
    let replies = ask(&mut r, adapter, LkCommand::ReadState1, 0.0);
    assert!(matches!(replies[..], [LkReply::State1(s)] if s.errors == ErrorFlags::STALL));
    let replies = ask(&mut r, adapter, LkCommand::ClearErrors, 0.0);
    assert!(matches!(replies[..], [LkReply::ErrorsCleared(s)] if s.errors.is_empty()));
    assert!(r.torque_nm() > 0.9);
}

#[test]
fn dropped_replies_still_act() {
    let adapter = AdapterKind::UsbCanA;
    let mut r = rig(adapter);
    open(&mut r, adapter);
    r.drop_replies(2);
    assert!(ask(&mut r, adapter, torque(100), 0.0).is_empty());
    assert!(r.torque_nm() > 0.9);
    assert!(ask(&mut r, adapter, LkCommand::ReadState2, 0.0).is_empty());
    assert_eq!(ask(&mut r, adapter, LkCommand::ReadState2, 0.0).len(), 1);
}

#[test]
fn a_disconnected_rig_is_silent_and_comes_back_closed() {
    let adapter = AdapterKind::Slcan;
    let mut r = rig(adapter);
    open(&mut r, adapter);
    ask(&mut r, adapter, torque(100), 0.0);
    r.disconnect();
    assert!(!r.is_connected());
    assert!(ask(&mut r, adapter, LkCommand::MotorOff, 0.01).is_empty());
    r.inject_garbage(b"xx");
    assert_eq!(r.poll_output(), None);
    // The motor never heard the off: it keeps its last command.
    assert!(r.torque_nm() > 0.9);
    r.reconnect();
    assert!(!r.is_adapter_open());
    open(&mut r, adapter);
    assert_eq!(
        ask(&mut r, adapter, LkCommand::MotorOff, 0.02),
        [LkReply::MotorOff]
    );
}

#[test]
fn time_advances_in_whole_substeps_and_big_jumps_are_bounded() {
    let mut r = rig(AdapterKind::Slcan);
    r.advance(0.0123);
    assert!((r.time_secs() - 0.0123).abs() < 1e-12);
    r.advance(0.001); // earlier: ignored
    assert!((r.time_secs() - 0.0123).abs() < 1e-12);
    r.advance(f64::NAN);
    r.advance(3600.0);
    assert!((r.time_secs() - 3600.0).abs() < 1e-6);
}
