//! Every safety path of the rig session, each ending with motor off (0x80)
//! written, nothing but motor off after it (then the adapter's close), and
//! the session Idle with the reason named.

mod common;

use bowden_core::Scenario;
use bowden_rig::lk::{ErrorFlags, LkCommand, LkReply, MotorState, State1};
use bowden_rig::secondary_encoder::{SecondaryEncoderFrame, SecondaryFlags};
use bowden_rig::virtual_rig::SecondaryNode;
use bowden_rig::{
    AdapterKind, AngleRead, FeedbackSource, RigConfig, SessionState, StopReason, VirtualRigConfig,
};
use common::{armed, assert_exit, reply, state1_ok, state2, wrote, Bench, Wrote};

const BOTH: [AdapterKind; 3] = [AdapterKind::Slcan, AdapterKind::UsbCanA, AdapterKind::GsUsb];

fn bench(scenario: &Scenario, adapter: AdapterKind, config: RigConfig) -> Bench {
    Bench::new(
        scenario,
        RigConfig { adapter, ..config },
        VirtualRigConfig {
            adapter,
            ..VirtualRigConfig::default()
        },
    )
}

/// Every torque command the session wrote, in iqControl counts.
fn torques(adapter: AdapterKind, bytes: &[u8]) -> Vec<i16> {
    wrote(adapter, bytes)
        .into_iter()
        .filter_map(|w| match w {
            Wrote::Command(LkCommand::Torque(iq)) => Some(iq.get()),
            _ => None,
        })
        .collect()
}

/// Runs until the session leaves Running, or `periods` pass.
fn run(b: &mut Bench, periods: usize) {
    for _ in 0..periods {
        if b.session.state() != SessionState::Running {
            break;
        }
        b.step();
    }
}

#[test]
fn stop_writes_motor_off_and_ends_idle() {
    for adapter in BOTH {
        let mut b = bench(&Scenario::default(), adapter, RigConfig::default());
        b.start();
        run(&mut b, 20);
        b.take_written();
        b.session.stop(b.now);
        b.pump();
        assert_eq!(b.session.stop_reason(), Some(StopReason::Requested));
        assert_exit(&b.session, adapter, &b.written);
        assert!(!b.rig.is_motor_on());
        assert_eq!(b.rig.torque_nm(), 0.0);
    }
}

#[test]
fn disconnect_writes_motor_off_and_ends_idle_at_once() {
    for adapter in BOTH {
        for periods in [0, 20] {
            let mut b = bench(&Scenario::default(), adapter, RigConfig::default());
            b.start();
            run(&mut b, periods);
            b.take_written();
            b.session.disconnect(b.now);
            // No pump: the port is going away; the bytes are already queued.
            let bytes = b.session.poll_output().unwrap();
            assert_eq!(b.session.stop_reason(), Some(StopReason::Disconnected));
            assert_exit(&b.session, adapter, &bytes);
        }
        // From Connected too: the motor may have been left on.
        let mut b = bench(&Scenario::default(), adapter, RigConfig::default());
        b.session.connect(0.0).unwrap();
        b.session.poll_output();
        b.session.disconnect(0.0);
        assert_exit(
            &b.session,
            adapter,
            &b.session.clone().poll_output().unwrap(),
        );
    }
}

#[test]
fn torque_is_clamped_to_the_configured_limit() {
    for adapter in BOTH {
        let config = RigConfig {
            torque_limit_nm: 0.5,
            ..RigConfig::default()
        };
        let mut b = bench(&Scenario::default(), adapter, config);
        assert_eq!(b.session.torque_limit_nm(), 0.5);
        b.start();
        run(&mut b, 100);
        let r = b.session.recording();
        assert!(r.tau_cmd_nm.iter().all(|t| t.abs() <= 0.5));
        assert!(
            r.tau_cmd_nm.contains(&0.5),
            "the limit should bind on a 60° step"
        );
        let sent = torques(adapter, &b.written);
        assert_eq!(sent.len(), 101);
        // 0.5 N·m is 51.7 counts, rounded to 52.
        assert!(sent.iter().all(|iq| iq.abs() <= 52), "{sent:?}");
        assert_eq!(sent.iter().max(), Some(&52));
    }
}

#[test]
fn torque_is_clamped_to_the_scenarios_limit() {
    let mut scenario = Scenario::default();
    scenario.set("tau_max_nm", "0.3").unwrap();
    let mut b = bench(&scenario, AdapterKind::Slcan, RigConfig::default());
    assert_eq!(b.session.torque_limit_nm(), 0.3);
    b.start();
    run(&mut b, 100);
    let sent = torques(AdapterKind::Slcan, &b.written);
    // 0.3 N·m is 31.03 counts.
    assert_eq!(sent.iter().map(|iq| iq.abs()).max(), Some(31));
}

#[test]
fn torque_above_the_motors_peak_is_refused() {
    let config = RigConfig {
        torque_limit_nm: 2.51,
        ..RigConfig::default()
    };
    assert!(bowden_rig::RigSession::new(&Scenario::default(), config).is_err());
}

#[test]
fn leaving_the_soft_angle_limits_stops() {
    for adapter in BOTH {
        let config = RigConfig {
            angle_min_rad: -0.2,
            angle_max_rad: 30f64.to_radians(),
            ..RigConfig::default()
        };
        let mut b = bench(&Scenario::default(), adapter, config);
        b.start();
        run(&mut b, 200);
        let Some(StopReason::AngleLimit { theta_rad }) = b.session.stop_reason() else {
            panic!("{:?}", b.session.stop_reason())
        };
        assert!(theta_rad > 30f64.to_radians() && theta_rad < 35f64.to_radians());
        assert_exit(&b.session, adapter, &b.written);
    }
}

#[test]
fn exceeding_the_velocity_limit_stops() {
    for adapter in BOTH {
        let config = RigConfig {
            velocity_limit_rad_s: 2.0,
            ..RigConfig::default()
        };
        let mut b = bench(&Scenario::default(), adapter, config);
        b.start();
        run(&mut b, 200);
        let Some(StopReason::VelocityLimit { omega_rad_s }) = b.session.stop_reason() else {
            panic!("{:?}", b.session.stop_reason())
        };
        assert!(omega_rad_s > 2.0 && omega_rad_s < 3.0, "{omega_rad_s}");
        assert_exit(&b.session, adapter, &b.written);
    }
}

#[test]
fn three_silent_periods_trip_the_watchdog_while_running() {
    // Replying to the command before: three torque commands unanswered. A
    // fresh read: three reads unanswered, and the two periods whose read
    // had waited half a period commanded on the last angle there was (the
    // bench's host wakes only at ticks, so they go out at the next one).
    for (angle_read, silent_frames, commands) in
        [(AngleRead::Reply, 3, 3), (AngleRead::Fresh, 5, 2)]
    {
        for adapter in BOTH {
            let config = RigConfig {
                angle_read,
                ..RigConfig::default()
            };
            let mut b = bench(&Scenario::default(), adapter, config);
            b.start();
            run(&mut b, 10);
            b.take_written();
            // The motor answers again by the time motor off arrives.
            b.rig.drop_replies(silent_frames);
            for _ in 0..3 {
                b.step();
                assert_eq!(b.session.state(), SessionState::Running);
            }
            b.step();
            assert_eq!(
                b.session.stop_reason(),
                Some(StopReason::Watchdog { ms: 15.0 }),
                "{angle_read:?}"
            );
            assert_exit(&b.session, adapter, &b.written);
            assert_eq!(
                torques(adapter, &b.written).len(),
                commands,
                "{angle_read:?}"
            );
        }
    }
}

#[test]
fn the_watchdog_also_guards_arming() {
    let mut s = bowden_rig::RigSession::new(&Scenario::default(), RigConfig::default()).unwrap();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    for k in 1..=6 {
        s.tick(k as f64 * 0.005);
    }
    assert_eq!(s.stop_reason(), Some(StopReason::Watchdog { ms: 15.0 }));
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
}

#[test]
fn a_disconnected_rig_trips_the_watchdog() {
    for adapter in BOTH {
        let mut b = bench(&Scenario::default(), adapter, RigConfig::default());
        b.start();
        run(&mut b, 10);
        b.rig.disconnect();
        b.take_written();
        for _ in 0..10 {
            b.step();
        }
        assert_eq!(
            b.session.stop_reason(),
            Some(StopReason::Watchdog { ms: 15.0 })
        );
        // Nobody echoes: three motor-off frames, then the close.
        assert_exit(&b.session, adapter, &b.written);
        let offs = wrote(adapter, &b.written)
            .into_iter()
            .filter(|w| *w == Wrote::Command(LkCommand::MotorOff))
            .count();
        assert_eq!(offs, 3, "{adapter:?}");
    }
}

#[test]
fn a_motor_error_flag_stops_within_one_state1_poll() {
    for adapter in BOTH {
        let mut b = bench(&Scenario::default(), adapter, RigConfig::default());
        b.start();
        run(&mut b, 5);
        b.take_written();
        b.rig.raise_errors(ErrorFlags::OVER_CURRENT);
        run(&mut b, 21);
        assert_eq!(
            b.session.stop_reason(),
            Some(StopReason::MotorError(ErrorFlags::OVER_CURRENT))
        );
        assert_eq!(
            b.session.stop_reason().unwrap().to_string(),
            "motor error: over-current"
        );
        assert_exit(&b.session, adapter, &b.written);
    }
}

#[test]
fn every_error_bit_stops() {
    for bit in 0..8 {
        let mut s = armed(&Scenario::default(), RigConfig::default(), 0);
        s.start(0.0).unwrap();
        let flags = ErrorFlags(1 << bit);
        let s1 = State1 {
            errors: flags,
            ..state1_ok()
        };
        s.receive_frame(&reply(LkReply::State1(s1)), 0.001);
        assert_eq!(s.stop_reason(), Some(StopReason::MotorError(flags)));
        s.receive_frame(&reply(LkReply::MotorOff), 0.002);
        assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
    }
}

#[test]
fn a_motor_that_reports_itself_off_stops() {
    let mut s = armed(&Scenario::default(), RigConfig::default(), 0);
    s.start(0.0).unwrap();
    let off = State1 {
        motor_state: MotorState::Off,
        ..state1_ok()
    };
    s.receive_frame(&reply(LkReply::State1(off)), 0.001);
    assert_eq!(s.stop_reason(), Some(StopReason::MotorReportedOff));
    s.receive_frame(&reply(LkReply::MotorOff), 0.002);
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
}

#[test]
fn an_adapter_error_while_armed_stops() {
    let mut s = armed(&Scenario::default(), RigConfig::default(), 0);
    // The open sequence's three acks, then one per frame.
    s.receive(b"\r\r\rz\rz\r", 0.0);
    s.start(0.0).unwrap();
    s.receive(b"\x07", 0.001);
    assert_eq!(s.stop_reason(), Some(StopReason::AdapterError));
    s.receive_frame(&reply(LkReply::MotorOff), 0.002);
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
    assert_eq!(s.stats().adapter_errors, 1);
}

#[test]
fn an_adapter_that_refuses_to_open_ends_idle() {
    let mut s = bowden_rig::RigSession::new(&Scenario::default(), RigConfig::default()).unwrap();
    s.connect(0.0).unwrap();
    s.poll_output();
    // Lawicel answers BEL to `C` on a closed channel: harmless. BEL to `O`
    // is not.
    s.receive(b"\x07\r", 0.0);
    assert_eq!(s.state(), SessionState::Connected);
    s.receive(b"\x07", 0.0);
    assert_eq!(s.stop_reason(), Some(StopReason::AdapterRefusedOpen));
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
}

fn secondary_config() -> (RigConfig, VirtualRigConfig) {
    let feedback = FeedbackSource::secondary(8192);
    let FeedbackSource::SecondaryEncoder { id, counts_per_rev } = feedback else {
        unreachable!()
    };
    (
        RigConfig {
            feedback,
            ..RigConfig::default()
        },
        VirtualRigConfig {
            secondary: Some(SecondaryNode { id, counts_per_rev }),
            ..VirtualRigConfig::default()
        },
    )
}

#[test]
fn a_secondary_encoder_fault_stops() {
    let (config, _) = secondary_config();
    // The replies are fed by hand: no input-timeout pre-flight.
    let config = RigConfig {
        input_timeout_check: bowden_rig::InputTimeoutCheck::Skipped,
        ..config
    };
    let FeedbackSource::SecondaryEncoder { id, .. } = config.feedback else {
        unreachable!()
    };
    let mut s = bowden_rig::RigSession::new(&Scenario::default(), config).unwrap();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    s.receive_frame(&reply(LkReply::MotorRun), 0.0);
    s.receive_frame(&reply(state2(0, 0)), 0.0);
    assert_eq!(s.state(), SessionState::Arming, "waits for the secondary");
    let ok = SecondaryEncoderFrame {
        counts: 100,
        sequence: 1,
        flags: SecondaryFlags::default(),
    };
    s.receive_frame(&ok.to_frame(id), 0.0);
    assert_eq!(s.state(), SessionState::Armed);
    let fault = SecondaryEncoderFrame {
        flags: SecondaryFlags(SecondaryFlags::FAULT),
        sequence: 2,
        ..ok
    };
    s.receive_frame(&fault.to_frame(id), 0.005);
    assert_eq!(s.stop_reason(), Some(StopReason::SecondaryFault));
    s.receive_frame(&reply(LkReply::MotorOff), 0.006);
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
}

#[test]
fn a_silent_secondary_encoder_trips_its_watchdog() {
    let (config, _) = secondary_config();
    // The replies are fed by hand: no input-timeout pre-flight.
    let config = RigConfig {
        input_timeout_check: bowden_rig::InputTimeoutCheck::Skipped,
        ..config
    };
    let FeedbackSource::SecondaryEncoder { id, .. } = config.feedback else {
        unreachable!()
    };
    let mut s = bowden_rig::RigSession::new(&Scenario::default(), config).unwrap();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    s.receive_frame(&reply(LkReply::MotorRun), 0.0);
    s.receive_frame(&reply(state2(0, 0)), 0.0);
    let ok = SecondaryEncoderFrame {
        counts: 0,
        sequence: 1,
        flags: SecondaryFlags::default(),
    };
    s.receive_frame(&ok.to_frame(id), 0.0);
    s.start(0.0).unwrap();
    // The motor keeps answering; the encoder node has gone quiet.
    for k in 1..=5 {
        let now = k as f64 * 0.005;
        s.receive_frame(&reply(state2(0, 0)), now);
        s.tick(now);
    }
    assert_eq!(
        s.stop_reason(),
        Some(StopReason::SecondaryWatchdog { ms: 15.0 })
    );
    s.receive_frame(&reply(LkReply::MotorOff), 0.03);
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
}

/// A session at `link`'s scenario, Armed and started at t = 0 with a motor
/// that answered the arming and nothing after.
fn started_silent(link: &str) -> bowden_rig::RigSession {
    started_silent_reading(link, AngleRead::Fresh)
}

fn started_silent_reading(link: &str, angle_read: AngleRead) -> bowden_rig::RigSession {
    let scenario = bowden_core::link::decode(link).unwrap();
    let config = RigConfig {
        input_timeout_check: bowden_rig::InputTimeoutCheck::Skipped,
        angle_read,
        ..RigConfig::default()
    };
    let mut s = bowden_rig::RigSession::new(&scenario, config).unwrap();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    s.receive_frame(&reply(LkReply::MotorRun), 0.0);
    s.receive_frame(&reply(state2(0, 0)), 0.0);
    assert_eq!(s.state(), SessionState::Armed);
    s.start(0.0).unwrap();
    s
}

#[test]
fn the_watchdog_counts_time_at_10_khz() {
    // At h = 0.1 ms three periods are 0.3 ms: the watchdog is 15 ms, 150
    // periods, whatever h is.
    let mut s = started_silent("v=2&h_ms=0.1");
    let mut stopped_at = None;
    for k in 1..=200 {
        let now = f64::from(k) * 1e-4;
        s.tick(now);
        if s.state() != SessionState::Running {
            stopped_at = Some(k);
            break;
        }
    }
    assert_eq!(stopped_at, Some(150));
    assert_eq!(s.stop_reason(), Some(StopReason::Watchdog { ms: 15.0 }));
    s.receive_frame(&reply(LkReply::MotorOff), 0.0151);
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
}

#[test]
fn the_watchdog_counts_time_at_20_hz_between_ticks() {
    // At h = 50 ms a period is longer than the watchdog: the host watches
    // at the deadline the session names, and the motor is off 15 ms after
    // the unanswered command, not 50.
    let mut s = started_silent_reading("v=2&h_ms=50", AngleRead::Reply);
    // The first command went out at t = 0 and the motor answers at 1 ms:
    // nothing is awaited until the next command.
    s.receive_frame(&reply(state2(0, 0)), 0.001);
    assert_eq!(s.watchdog_deadline(), None);
    s.tick(0.05);
    assert_eq!(s.state(), SessionState::Running);
    let deadline = s.watchdog_deadline().expect("a command is awaited");
    assert!((deadline - 0.065).abs() < 1e-12, "{deadline}");
    s.watch(0.0649);
    assert_eq!(s.state(), SessionState::Running);
    s.watch(deadline);
    assert_eq!(s.stop_reason(), Some(StopReason::Watchdog { ms: 15.0 }));
    assert_eq!(s.state(), SessionState::Stopping);
    s.receive_frame(&reply(LkReply::MotorOff), 0.066);
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
}

#[test]
fn a_fresh_read_unanswered_at_20_hz_stops_15_ms_after_it_and_commands_nothing() {
    // At h = 50 ms a fresh read waits half a period for its reply, 25 ms:
    // longer than the watchdog, which stops first. No command goes out on
    // an angle from before the period.
    let mut s = started_silent("v=2&h_ms=50");
    assert!(s.awaiting_read());
    assert_eq!(s.wake_deadline(), Some(0.015));
    s.watch(0.0149);
    assert_eq!(s.state(), SessionState::Running);
    s.watch(0.015);
    assert_eq!(s.stop_reason(), Some(StopReason::Watchdog { ms: 15.0 }));
    assert!(!s.awaiting_read());
    let out = s.clone().poll_output().unwrap();
    assert_eq!(
        torques(AdapterKind::Slcan, &out),
        Vec::<i16>::new(),
        "no torque command"
    );
    assert_eq!(s.recording().len(), 0);
    s.receive_frame(&reply(LkReply::MotorOff), 0.016);
    assert_exit(&s, AdapterKind::Slcan, &s.clone().poll_output().unwrap());
}

#[test]
fn a_fresh_read_answered_late_is_commanded_on_the_latest_angle_and_counted() {
    // At 200 Hz the read's wait (2.5 ms) comes before the watchdog (15 ms):
    // the period is commanded then, on the angle of the reply before.
    let mut s = started_silent("v=2");
    assert_eq!(s.wake_deadline(), Some(0.0025));
    s.poll_output();
    s.watch(0.0025);
    assert_eq!(s.state(), SessionState::Running);
    assert!(!s.awaiting_read());
    assert_eq!(s.stats().late_reads, 1);
    assert_eq!(
        torques(AdapterKind::Slcan, &s.poll_output().unwrap()).len(),
        1
    );
    let r = s.recording();
    assert_eq!(
        (r.len(), r.t_s[0]),
        (1, 0.0),
        "the sample is the period's, at its start"
    );
    // The late reply, then the next period on time: one more torque, and
    // no more late periods.
    s.receive_frame(&reply(state2(0, 0)), 0.003);
    assert!(
        s.poll_output().is_none(),
        "a reply with no period waiting commands nothing"
    );
    s.tick(0.005);
    s.receive_frame(&reply(state2(0, 0)), 0.0055);
    assert_eq!(
        torques(AdapterKind::Slcan, &s.poll_output().unwrap()).len(),
        1
    );
    assert_eq!(s.stats().late_reads, 1);
    assert_eq!(s.recording().len(), 2);
}

#[test]
fn a_diverging_observer_faults_within_one_period_and_sends_no_command_from_it() {
    // k2 = 20000 at h = 5 ms: the explicit observer's linear part has a
    // pole far outside the unit circle. Before, its NaN became zero torque,
    // period after period, and the arm ran to its angle limit.
    for adapter in BOTH {
        let scenario = bowden_core::link::decode("v=1&k2=20000").unwrap();
        let mut b = bench(&scenario, adapter, RigConfig::default());
        b.start();
        run(&mut b, 400);
        let reason = b.session.stop_reason();
        let Some(StopReason::Diverged { vel_hat_rad_s, .. }) = reason else {
            panic!("{reason:?}");
        };
        let limit = 10.0 * RigConfig::default().velocity_limit_rad_s;
        assert!(
            !vel_hat_rad_s.is_finite() || vel_hat_rad_s.abs() > limit,
            "{vel_hat_rad_s}"
        );
        // Every recorded sample had a sane estimate and sent its command;
        // the diverged period sent motor off instead.
        let r = b.session.recording();
        assert!(r
            .vel_hat_rad_s
            .iter()
            .all(|v| v.is_finite() && v.abs() <= limit));
        assert_eq!(torques(adapter, &b.written).len(), r.len());
        assert!(r.len() < 50, "stopped after {} periods", r.len());
        assert_exit(&b.session, adapter, &b.written);
    }
}
