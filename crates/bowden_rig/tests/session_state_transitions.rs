//! Every transition of the rig session: Idle → Connected → Arming → Armed →
//! Running → Stopping → Idle, what each writes, and the calls each refuses.

mod common;

use bowden_core::Scenario;
use bowden_rig::lk::{LkCommand, LkReply, MotorId, ReplyIdBase};
use bowden_rig::usbcana::Settings;
use bowden_rig::{
    AdapterKind, AngleRead, Bitrate, ConfigError, FeedbackSource, InputTimeoutCheck, RigConfig,
    RigSession, SessionError, SessionState, StopReason, VirtualRigConfig,
};
use common::{armed, assert_exit, command_bytes, reply, state1_ok, state2, wrote, Bench, Wrote};

const BOTH: [AdapterKind; 2] = [AdapterKind::Slcan, AdapterKind::UsbCanA];

/// The replies are fed by hand here: arming without the input-timeout
/// pre-flight, which has its own tests below.
fn config(adapter: AdapterKind) -> RigConfig {
    RigConfig {
        adapter,
        input_timeout_check: InputTimeoutCheck::Skipped,
        ..RigConfig::default()
    }
}

#[test]
fn connect_opens_the_adapter_at_1_mbit() {
    let s = Scenario::default();
    let mut slcan = RigSession::new(&s, config(AdapterKind::Slcan)).unwrap();
    slcan.connect(0.0).unwrap();
    assert_eq!(slcan.state(), SessionState::Connected);
    assert_eq!(slcan.poll_output().unwrap(), b"C\rS8\rO\r");

    let mut usb = RigSession::new(&s, config(AdapterKind::UsbCanA)).unwrap();
    usb.connect(0.0).unwrap();
    assert_eq!(
        usb.poll_output().unwrap(),
        Settings::new(Bitrate::Mbps1).encode()
    );
}

#[test]
fn arming_waits_for_the_run_echo_and_a_state2_reply() {
    for adapter in BOTH {
        let mut s = RigSession::new(&Scenario::default(), config(adapter)).unwrap();
        s.connect(0.0).unwrap();
        s.poll_output();
        s.arm(0.0).unwrap();
        assert_eq!(s.state(), SessionState::Arming);
        let expected = [
            command_bytes(adapter, LkCommand::MotorRun),
            command_bytes(adapter, LkCommand::ReadState2),
        ]
        .concat();
        assert_eq!(s.poll_output().unwrap(), expected);
        // Until the echo, each period asks again.
        s.tick(0.005);
        assert_eq!(s.poll_output().unwrap(), expected);
        s.receive_frame(&reply(state2(1234, 0)), 0.005);
        assert_eq!(s.state(), SessionState::Arming);
        s.receive_frame(&reply(LkReply::MotorRun), 0.006);
        assert_eq!(s.state(), SessionState::Armed);
        // The angle at arming is zero.
        assert_eq!(s.feedback().unwrap().theta_rad, 0.0);
    }
}

#[test]
fn armed_reads_state2_every_period_and_state1_every_20() {
    let mut s = armed(&Scenario::default(), RigConfig::default(), 100);
    let mut state1 = 0;
    for k in 1..=40 {
        s.tick(k as f64 * 0.005);
        let w = wrote(AdapterKind::Slcan, &s.poll_output().unwrap());
        assert!(w.contains(&Wrote::Command(LkCommand::ReadState2)));
        state1 += w
            .iter()
            .filter(|c| **c == Wrote::Command(LkCommand::ReadState1))
            .count();
        s.receive_frame(&reply(state2(100, 0)), k as f64 * 0.005);
    }
    assert_eq!(state1, 2);
    assert_eq!(s.state(), SessionState::Armed);
}

#[test]
fn start_reads_the_angle_then_commands_on_its_reply_every_period() {
    // The default, a fresh read: each period sends state 2 (0x9C) at its
    // start, and its torque command only when the reply is in, on the
    // angle that reply carries; the sample is recorded at the period's
    // start.
    let mut s = armed(&Scenario::default(), RigConfig::default(), 100);
    s.start(1.0).unwrap();
    assert_eq!(s.state(), SessionState::Running);
    for k in 0..=5 {
        let t = 1.0 + k as f64 * 0.005;
        if k > 0 {
            s.tick(t);
        }
        let w = wrote(AdapterKind::Slcan, &s.poll_output().unwrap());
        assert_eq!(w, [Wrote::Command(LkCommand::ReadState2)], "period {k}");
        assert!(s.awaiting_read());
        assert_eq!(s.recording().len(), k);
        // The arm has moved by 10 counts of the rotor's encoder.
        s.receive_frame(&reply(state2(110, 0)), t + 0.0004);
        let w = wrote(AdapterKind::Slcan, &s.poll_output().unwrap());
        assert!(matches!(w[0], Wrote::Command(LkCommand::Torque(iq)) if iq.get() > 0));
        let r = s.recording();
        assert_eq!(r.len(), k + 1);
        assert!((r.t_s[k] - k as f64 * 0.005).abs() < 1e-12);
        assert!(r.theta_rad[k] > 0.0, "the angle of this period's read");
    }
    assert_eq!(s.stats().late_reads, 0);
    assert_eq!(s.recording().angle_read, AngleRead::Fresh);
}

#[test]
fn start_sends_torque_at_once_and_every_period_on_replies() {
    let config = RigConfig {
        angle_read: AngleRead::Reply,
        ..RigConfig::default()
    };
    let mut s = armed(&Scenario::default(), config, 100);
    s.start(1.0).unwrap();
    assert_eq!(s.state(), SessionState::Running);
    let w = wrote(AdapterKind::Slcan, &s.poll_output().unwrap());
    assert!(matches!(w[0], Wrote::Command(LkCommand::Torque(iq)) if iq.get() > 0));
    assert_eq!(s.recording().len(), 1);
    assert_eq!(s.recording().t_s[0], 0.0);
    for k in 1..=5 {
        s.receive_frame(&reply(state2(100, 0)), 1.0 + k as f64 * 0.005);
        s.tick(1.0 + k as f64 * 0.005);
        let w = wrote(AdapterKind::Slcan, &s.poll_output().unwrap());
        assert!(matches!(w[0], Wrote::Command(LkCommand::Torque(_))));
    }
    assert_eq!(s.recording().len(), 6);
}

#[test]
fn stop_passes_through_stopping_until_the_echo() {
    for adapter in BOTH {
        let mut s = armed(&Scenario::default(), config(adapter), 0);
        s.start(0.0).unwrap();
        s.poll_output();
        s.stop(0.005);
        assert_eq!(s.state(), SessionState::Stopping);
        assert_eq!(s.stop_reason(), Some(StopReason::Requested));
        // Replies to earlier commands do not end it; the echo does.
        s.receive_frame(&reply(state2(0, 0)), 0.006);
        assert_eq!(s.state(), SessionState::Stopping);
        s.receive_frame(&reply(LkReply::MotorOff), 0.006);
        assert_exit(&s, adapter, &s.clone().poll_output().unwrap());
    }
}

#[test]
fn stopping_gives_up_on_the_echo_after_three_frames() {
    let mut s = armed(&Scenario::default(), RigConfig::default(), 0);
    s.stop(0.0);
    for k in 1..=3 {
        assert_eq!(s.state(), SessionState::Stopping);
        s.tick(k as f64 * 0.005);
    }
    let bytes = s.poll_output().unwrap();
    assert_exit(&s, AdapterKind::Slcan, &bytes);
    assert_eq!(
        common::count(&bytes, &common::motor_off(AdapterKind::Slcan)),
        3
    );
}

#[test]
fn a_finished_experiment_stops_itself() {
    let mut scenario = Scenario::default();
    scenario.set("dur_s", "0.1").unwrap();
    for adapter in BOTH {
        let mut b = Bench::with_adapter(&scenario, adapter);
        b.start();
        for _ in 0..30 {
            b.step();
        }
        assert_eq!(b.session.stop_reason(), Some(StopReason::Completed));
        assert_exit(&b.session, adapter, &b.written);
        // t = 0, 0.005 … 0.1: the simulator's 21 rows.
        assert_eq!(b.session.recording().len(), 21);
    }
}

#[test]
fn calls_in_the_wrong_state_are_refused_and_change_nothing() {
    let mut s = RigSession::new(&Scenario::default(), RigConfig::default()).unwrap();
    let refused = |action, state| Err(SessionError { action, state });
    assert_eq!(s.arm(0.0), refused("arm", SessionState::Idle));
    assert_eq!(s.start(0.0), refused("start", SessionState::Idle));
    s.stop(0.0);
    s.disconnect(0.0);
    assert_eq!(s.poll_output(), None);
    s.connect(0.0).unwrap();
    assert_eq!(s.connect(0.0), refused("connect", SessionState::Connected));
    assert_eq!(s.start(0.0), refused("start", SessionState::Connected));
    s.arm(0.0).unwrap();
    assert_eq!(s.start(0.0), refused("start", SessionState::Arming));
    assert_eq!(
        s.start(0.0).unwrap_err().to_string(),
        "cannot start while arming"
    );
    assert_eq!(s.state(), SessionState::Arming);
}

#[test]
fn after_idle_a_session_connects_again() {
    let mut b = Bench::with_adapter(&Scenario::default(), AdapterKind::Slcan);
    b.start();
    b.step();
    b.session.stop(b.now);
    b.pump();
    assert_eq!(b.session.state(), SessionState::Idle);
    b.start();
    assert_eq!(b.session.stop_reason(), None);
    assert_eq!(b.session.recording().len(), 1);
}

#[test]
fn replies_from_other_motors_are_ignored() {
    // Hand-fed: see `config`.
    let mut s = RigSession::new(&Scenario::default(), config(AdapterKind::Slcan)).unwrap();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    let other = MotorId::new(2).unwrap();
    s.receive_frame(&LkReply::MotorRun.to_frame(other, ReplyIdBase::V236), 0.0);
    s.receive_frame(
        &state2(5, 0).to_frame(other, ReplyIdBase::SameAsCommand),
        0.0,
    );
    assert_eq!(s.state(), SessionState::Arming);
    assert_eq!(s.stats().ignored_frames, 2);
    // Motor 1 on the V2.35 identifier counts.
    let me = MotorId::new(1).unwrap();
    s.receive_frame(
        &LkReply::MotorRun.to_frame(me, ReplyIdBase::SameAsCommand),
        0.0,
    );
    s.receive_frame(&state2(5, 0).to_frame(me, ReplyIdBase::SameAsCommand), 0.0);
    assert_eq!(s.state(), SessionState::Armed);
}

#[test]
fn bad_configurations_name_the_problem() {
    let s = Scenario::default();
    let cases: &[(RigConfig, &str)] = &[
        (
            RigConfig {
                torque_limit_nm: 2.6,
                ..RigConfig::default()
            },
            "`torque_limit_nm`: 2.6 is out of range; allowed: 0.01 to 2.5 N·m",
        ),
        (
            RigConfig {
                torque_limit_nm: 0.0,
                ..RigConfig::default()
            },
            "`torque_limit_nm`: 0 is out of range; allowed: 0.01 to 2.5 N·m",
        ),
        (
            RigConfig {
                angle_min_rad: 0.5,
                ..RigConfig::default()
            },
            "angle limits [0.5, 3.141592653589793] rad must satisfy min < 0 < max",
        ),
        (
            RigConfig {
                velocity_limit_rad_s: f64::NAN,
                ..RigConfig::default()
            },
            "`velocity_limit_deg_s`: NaN is out of range; allowed: 1 to 20000 deg/s",
        ),
        (
            RigConfig {
                watchdog_ms: 0.0,
                ..RigConfig::default()
            },
            "`watchdog_ms`: 0 is out of range; allowed: 1 to 1000 ms",
        ),
        (
            RigConfig {
                watchdog_ms: f64::INFINITY,
                ..RigConfig::default()
            },
            "`watchdog_ms`: inf is out of range; allowed: 1 to 1000 ms",
        ),
        (
            RigConfig {
                state1_every: 0,
                ..RigConfig::default()
            },
            "`state1_every` must be at least 1",
        ),
        (
            RigConfig {
                bitrate: Bitrate::Kbps400,
                ..RigConfig::default()
            },
            "SLCAN cannot select 400 kbit/s",
        ),
        (
            RigConfig {
                feedback: FeedbackSource::secondary(0),
                ..RigConfig::default()
            },
            "`secondary_encoder_cpr`: 0 is out of range; allowed: whole numbers 1 to 16777216",
        ),
    ];
    for (config, message) in cases {
        let err = RigSession::new(&s, *config).unwrap_err();
        assert_eq!(err.to_string(), *message);
    }
    let mut sweep = Scenario::default();
    sweep.set("exp", "sweep").unwrap();
    assert_eq!(
        RigSession::new(&sweep, RigConfig::default()).unwrap_err(),
        ConfigError::SweepNotSupported
    );
    // USB-CAN-A can do 400k.
    let usb = RigConfig {
        adapter: AdapterKind::UsbCanA,
        bitrate: Bitrate::Kbps400,
        ..RigConfig::default()
    };
    assert!(RigSession::new(&s, usb).is_ok());
}

/// What the pre-flight writes when it starts and when it has its proof:
/// clear the flags, run, read state 2.
const CLEAR_RUN_READ: [LkCommand; 3] = [
    LkCommand::ClearErrors,
    LkCommand::MotorRun,
    LkCommand::ReadState2,
];

/// A session armed with the pre-flight, answered by hand up to the state-1
/// question: returns it and the time the question went out.
fn preflight_to_the_question(adapter: AdapterKind) -> (RigSession, f64) {
    let config = RigConfig {
        adapter,
        ..RigConfig::default()
    };
    assert_eq!(
        config.input_timeout_check,
        InputTimeoutCheck::Required { pause_ms: 100.0 }
    );
    let mut s = RigSession::new(&Scenario::default(), config).unwrap();
    s.connect(0.0).unwrap();
    s.poll_output();
    s.arm(0.0).unwrap();
    // Clear the flags first, then run, then read state 2.
    assert_eq!(
        wrote(adapter, &s.poll_output().unwrap()),
        CLEAR_RUN_READ.map(Wrote::Command)
    );
    s.receive_frame(&reply(LkReply::ErrorsCleared(state1_ok())), 0.001);
    s.receive_frame(&reply(LkReply::MotorRun), 0.001);
    s.receive_frame(&reply(state2(100, 0)), 0.001);
    // Three periods of zero torque, each answered.
    let mut t = 0.0;
    for _ in 0..bowden_rig::session::PREFLIGHT_HOLD_PERIODS {
        t += 0.005;
        s.tick(t);
        let w = wrote(adapter, &s.poll_output().unwrap());
        assert_eq!(w.len(), 1, "{w:?}");
        let Wrote::Command(LkCommand::Torque(iq)) = w[0] else {
            panic!("{w:?}");
        };
        assert_eq!(iq.get(), 0);
        s.receive_frame(
            &reply(LkReply::Torque(bowden_rig::lk::State2 {
                temperature_c: 30,
                iq_raw: 0,
                speed_dps: 0,
                encoder: 100,
            })),
            t + 0.001,
        );
        assert_eq!(s.state(), SessionState::Arming);
    }
    // Then nothing at all for 100 ms: the watchdog has nothing to wait on.
    t += 0.005;
    s.tick(t);
    let pause_from = t;
    assert_eq!(s.poll_output(), None);
    while t < pause_from + 0.1 - 0.005 + 1e-9 {
        t += 0.005;
        s.tick(t);
        if t < pause_from + 0.1 - 1e-9 {
            assert_eq!(s.poll_output(), None, "at {t}");
        }
        assert_eq!(s.state(), SessionState::Arming);
    }
    let w = wrote(adapter, &s.poll_output().unwrap());
    assert_eq!(w, vec![Wrote::Command(LkCommand::ReadState1)]);
    (s, t)
}

#[test]
fn arming_proves_the_motors_input_timeout_before_it_arms() {
    for adapter in BOTH {
        let (mut s, t) = preflight_to_the_question(adapter);
        let timed_out = bowden_rig::lk::State1 {
            errors: bowden_rig::lk::ErrorFlags::INPUT_TIMEOUT,
            ..state1_ok()
        };
        s.receive_frame(&reply(LkReply::State1(timed_out)), t + 0.001);
        // Proven: the flag is cleared, the motor runs again, and arming
        // ends on fresh replies.
        assert_eq!(
            wrote(adapter, &s.poll_output().unwrap()),
            CLEAR_RUN_READ.map(Wrote::Command)
        );
        assert_eq!(s.state(), SessionState::Arming);
        s.receive_frame(&reply(LkReply::ErrorsCleared(state1_ok())), t + 0.002);
        s.receive_frame(&reply(LkReply::MotorRun), t + 0.002);
        s.receive_frame(&reply(state2(100, 0)), t + 0.002);
        assert_eq!(s.state(), SessionState::Armed);
    }
}

#[test]
fn arming_is_refused_when_the_motor_keeps_running_through_the_pause() {
    for adapter in BOTH {
        let (mut s, t) = preflight_to_the_question(adapter);
        s.receive_frame(&reply(LkReply::State1(state1_ok())), t + 0.001);
        assert_eq!(
            s.stop_reason(),
            Some(StopReason::NoInputTimeout { pause_ms: 100.0 })
        );
        assert!(s.stop_reason().unwrap().is_fault());
        assert!(s
            .stop_reason()
            .unwrap()
            .to_string()
            .contains("enable its input-signal timeout"));
        s.receive_frame(&reply(LkReply::MotorOff), t + 0.002);
        assert_exit(&s, adapter, &s.clone().poll_output().unwrap());
    }
}

#[test]
fn the_virtual_motors_timeout_passes_the_pre_flight_and_a_motor_without_one_is_refused() {
    for adapter in BOTH {
        for (timeout, skip, armed) in [
            (Some(50.0), false, true),
            (None, false, false),
            (None, true, true),
        ] {
            let check = if skip {
                InputTimeoutCheck::Skipped
            } else {
                InputTimeoutCheck::DEFAULT
            };
            let mut b = Bench::new(
                &Scenario::default(),
                RigConfig {
                    adapter,
                    input_timeout_check: check,
                    ..RigConfig::default()
                },
                VirtualRigConfig {
                    adapter,
                    input_timeout_ms: timeout,
                    ..VirtualRigConfig::default()
                },
            );
            b.session.connect(0.0).unwrap();
            b.session.arm(0.0).unwrap();
            b.pump();
            for _ in 0..60 {
                if b.session.state() != SessionState::Arming {
                    break;
                }
                b.step();
            }
            if armed {
                assert_eq!(
                    b.session.state(),
                    SessionState::Armed,
                    "{timeout:?} {skip}: {:?}",
                    b.session.stop_reason()
                );
                assert!(
                    b.rig.errors().is_empty(),
                    "the pre-flight clears what it raised"
                );
            } else {
                assert_eq!(
                    b.session.stop_reason(),
                    Some(StopReason::NoInputTimeout { pause_ms: 100.0 })
                );
                for _ in 0..5 {
                    b.step();
                }
                assert_eq!(b.session.state(), SessionState::Idle);
                assert!(!b.rig.is_motor_on());
            }
        }
    }
}
