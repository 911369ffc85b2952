//! The jog: a live target instead of the experiment, inside the angle
//! limits, under every safety rule of a run.

mod common;

use bowden_core::math::{deg_to_rad, rad_to_deg};
use bowden_core::Scenario;
use bowden_rig::session::JOG_MARGIN_RAD;
use bowden_rig::{AdapterKind, RigConfig, SessionState, StopReason, VirtualRigConfig};
use common::{assert_exit, Bench};

fn bench(scenario: &Scenario, config: RigConfig) -> Bench {
    Bench::new(scenario, config, VirtualRigConfig::default())
}

/// Armed, then jogging.
fn jogging(b: &mut Bench) {
    b.arm();
    assert!(b.session.snapshot().actions.jog);
    b.take_written();
    b.session.start_jog(b.now).unwrap();
    b.pump();
    assert_eq!(b.session.state(), SessionState::Running);
}

fn run_for(b: &mut Bench, secs: f64) {
    let periods = (secs / b.h).round() as usize;
    for _ in 0..periods {
        if b.session.state() != SessionState::Running {
            break;
        }
        b.step();
    }
}

#[test]
fn a_jog_holds_still_until_the_target_moves_then_reaches_it_on_a_ramp() {
    let mut b = bench(&Scenario::default(), RigConfig::default());
    jogging(&mut b);
    let jog = b.session.jog().expect("jogging");
    assert_eq!(jog.target_rad, 0.0);
    assert!(b.session.snapshot().actions.target);
    run_for(&mut b, 0.5);
    assert!(
        rad_to_deg(b.rig.angle_rad()).abs() < 0.5,
        "{}",
        b.rig.angle_rad()
    );

    assert_eq!(
        b.session.set_jog_target(deg_to_rad(30.0)),
        Ok(deg_to_rad(30.0))
    );
    // At the default 60 deg/s the ramp takes half a second; the reference
    // recorded climbs at that speed, not in one step.
    run_for(&mut b, 0.25);
    let reference = b.session.jog().unwrap().ref_rad;
    assert!(
        (rad_to_deg(reference) - 15.0).abs() < 0.5,
        "{}",
        rad_to_deg(reference)
    );
    run_for(&mut b, 2.0);
    let r = b.session.recording();
    let last = *r.theta_rad.last().unwrap();
    assert!(
        (rad_to_deg(last) - 30.0).abs() < 1.0,
        "{}",
        rad_to_deg(last)
    );
    let steps = r
        .ref_rad
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    assert!(steps <= deg_to_rad(60.0) * b.h * 1.01, "{steps}");

    // Two steps down from 30°: 10° (the table's default step).
    b.session.step_jog_target(-2.0).unwrap();
    assert!((rad_to_deg(b.session.jog().unwrap().target_rad) - 10.0).abs() < 1e-9);
    assert_eq!(b.session.state(), SessionState::Running);
}

#[test]
fn a_target_beyond_the_limits_is_brought_inside_them_and_the_arm_stays_in() {
    let config = RigConfig {
        angle_min_rad: -deg_to_rad(45.0),
        angle_max_rad: deg_to_rad(45.0),
        ..RigConfig::default()
    };
    let mut b = bench(&Scenario::default(), config);
    jogging(&mut b);
    let set = b.session.set_jog_target(deg_to_rad(500.0)).unwrap();
    assert!((set - (deg_to_rad(45.0) - JOG_MARGIN_RAD)).abs() < 1e-12);
    let jog = b.session.jog().unwrap();
    assert_eq!((jog.min_rad, jog.max_rad), (-set, set));
    run_for(&mut b, 2.0);
    assert_eq!(
        b.session.state(),
        SessionState::Running,
        "{:?}",
        b.session.stop_reason()
    );
    assert!((rad_to_deg(b.rig.angle_rad()) - 35.0).abs() < 1.5);
    // A step past the end stays at the end; not a number is refused.
    assert_eq!(b.session.step_jog_target(100.0), Ok(set));
    assert!(b.session.set_jog_target(f64::NAN).is_err());
    assert_eq!(b.session.jog().unwrap().target_rad, set);
}

#[test]
fn targets_are_refused_unless_jogging() {
    let mut b = bench(&Scenario::default(), RigConfig::default());
    b.arm();
    let err = b.session.set_jog_target(0.1).unwrap_err();
    assert_eq!(
        err.to_string(),
        "cannot set a jog target outside a jog while armed"
    );
    b.session.start(b.now).unwrap();
    b.pump();
    assert!(!b.session.snapshot().actions.target);
    assert!(b.session.set_jog_target(0.1).is_err());
    assert!(b.session.jog().is_none());
    assert!(!b.session.last_run_was_jog());
}

#[test]
fn stop_while_jogging_writes_motor_off() {
    let mut b = bench(&Scenario::default(), RigConfig::default());
    jogging(&mut b);
    b.session.set_jog_target(deg_to_rad(20.0)).unwrap();
    run_for(&mut b, 0.2);
    b.take_written();
    b.session.stop(b.now);
    b.pump();
    assert_eq!(b.session.stop_reason(), Some(StopReason::Requested));
    assert_exit(&b.session, AdapterKind::Slcan, &b.written);
    assert!(b.session.last_run_was_jog());
    assert!(b.session.jog().is_none());
}

#[test]
fn a_silent_motor_stops_a_jog_by_the_watchdog() {
    let mut b = bench(&Scenario::default(), RigConfig::default());
    jogging(&mut b);
    run_for(&mut b, 0.1);
    b.rig.drop_replies(1000);
    b.take_written();
    run_for(&mut b, 0.1);
    for _ in 0..5 {
        b.step();
    }
    assert_eq!(
        b.session.stop_reason(),
        Some(StopReason::Watchdog { ms: 15.0 })
    );
    assert_exit(&b.session, AdapterKind::Slcan, &b.written);
}

#[test]
fn a_diverging_observer_faults_a_jog_within_a_period() {
    let scenario = bowden_core::link::decode("v=1&k2=20000").unwrap();
    let mut b = bench(&scenario, RigConfig::default());
    jogging(&mut b);
    b.session.set_jog_target(deg_to_rad(20.0)).unwrap();
    run_for(&mut b, 2.0);
    assert!(
        matches!(b.session.stop_reason(), Some(StopReason::Diverged { .. })),
        "{:?}",
        b.session.stop_reason()
    );
    assert!(b.session.recording().len() < 50);
}
