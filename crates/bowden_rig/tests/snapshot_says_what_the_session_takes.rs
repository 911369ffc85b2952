//! The session's snapshot: the calls it takes in each state, the kind of its
//! last stop, and its counts. The page renders it and decides nothing.

use bowden_core::Scenario;
use bowden_rig::lk::ErrorFlags;
use bowden_rig::{
    Actions, InputTimeoutCheck, RigConfig, RigSession, SessionState, StopKind, StopReason,
};

fn session() -> RigSession {
    let config = RigConfig {
        input_timeout_check: InputTimeoutCheck::Skipped,
        ..RigConfig::default()
    };
    RigSession::new(&Scenario::default(), config).unwrap()
}

#[test]
fn each_state_allows_only_its_calls() {
    let mut s = session();
    let only_connect = Actions {
        connect: true,
        ..Actions::default()
    };
    assert_eq!(s.snapshot().actions, only_connect);
    assert!(s.arm(0.0).is_err(), "a new session is connected first");
    s.connect(0.0).unwrap();
    let snap = s.snapshot();
    assert_eq!(snap.state, SessionState::Connected);
    assert_eq!(
        snap.actions,
        Actions {
            arm: true,
            stop: true,
            ..Actions::default()
        }
    );
    s.arm(0.0).unwrap();
    assert_eq!(
        s.snapshot().actions,
        Actions {
            stop: true,
            ..Actions::default()
        }
    );
    assert!(s.start(0.0).is_err());
}

#[test]
fn after_a_disconnect_nothing_but_connect_is_allowed_and_after_a_stop_arming_reopens() {
    let mut s = session();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    s.disconnect(0.01);
    let snap = s.snapshot();
    assert_eq!(snap.stop.map(|r| r.kind()), Some(StopKind::Disconnect));
    assert!(!snap.actions.arm, "the port is gone: no arming");
    assert!(s.arm(0.02).is_err());
    // A stop on request leaves the port: arming opens the adapter again.
    let mut s = session();
    s.connect(0.0).unwrap();
    s.poll_output();
    s.arm(0.0).unwrap();
    s.stop(0.01);
    for k in 1..=4 {
        s.tick(0.01 + f64::from(k) * 0.005);
    }
    assert_eq!(s.state(), SessionState::Idle);
    let snap = s.snapshot();
    assert_eq!(snap.stop.map(|r| r.kind()), Some(StopKind::Request));
    assert!(snap.actions.arm);
    s.poll_output();
    s.arm(0.05).unwrap();
    assert_eq!(s.state(), SessionState::Arming);
    assert!(s.poll_output().unwrap().starts_with(b"C\rS8\rO\r"));
}

#[test]
fn stop_kinds_are_finished_request_disconnect_or_fault() {
    assert_eq!(StopReason::Completed.kind(), StopKind::Finished);
    assert_eq!(StopReason::Requested.kind(), StopKind::Request);
    assert_eq!(StopReason::Disconnected.kind(), StopKind::Disconnect);
    for fault in [
        StopReason::Watchdog { ms: 15.0 },
        StopReason::AngleLimit { theta_rad: 4.0 },
        StopReason::MotorError(ErrorFlags::INPUT_TIMEOUT),
        StopReason::AdapterError,
        StopReason::NoInputTimeout { pause_ms: 100.0 },
    ] {
        assert_eq!(fault.kind(), StopKind::Fault, "{fault}");
        assert!(fault.is_fault());
    }
}

#[test]
fn the_counts_follow_what_went_over_the_link() {
    let mut s = session();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    // Arming without the pre-flight: run (0x88) and state 2 (0x9C).
    assert_eq!(s.snapshot().counts.frames_sent, 2);
    s.tick(0.005);
    s.receive(b"garbage\r", 0.006);
    let c = s.snapshot().counts;
    assert_eq!(c.periods, 1);
    assert_eq!(c.garbage_bytes, 8);
    assert_eq!(c.frames_received, 0);
}
