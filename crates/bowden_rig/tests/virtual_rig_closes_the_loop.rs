//! A rig session and a virtual rig wired back to back, bytes of one fed to
//! the other, 5 ms per period: the simulator's default scenario (the paper's
//! twisting controller stepping to 60°) arms, runs and converges on the
//! rig's feedback through either adapter.

mod common;

use bowden_core::Scenario;
use bowden_rig::lk::ReplyIdBase;
use bowden_rig::virtual_rig::{SecondaryNode, SlcanFlavor};
use bowden_rig::{
    AdapterKind, AngleRead, FeedbackSource, RigConfig, SessionState, StopReason, VirtualRigConfig,
};
use common::Bench;

/// Runs `b` to the end of its experiment and returns the recording's final
/// angle error, degrees.
fn run_to_completion(b: &mut Bench) -> f64 {
    b.start();
    while b.session.state() == SessionState::Running {
        b.step();
    }
    assert_eq!(b.session.stop_reason(), Some(StopReason::Completed));
    assert_eq!(b.session.state(), SessionState::Idle);
    let r = b.session.recording();
    let last = r.len() - 1;
    (r.theta_rad[last] - r.ref_rad[last]).to_degrees()
}

#[test]
fn steps_to_60_degrees_through_either_adapter() {
    let scenario = Scenario::default();
    for adapter in [AdapterKind::Slcan, AdapterKind::UsbCanA] {
        let mut b = Bench::with_adapter(&scenario, adapter);
        let error_deg = run_to_completion(&mut b);
        let r = b.session.recording();
        assert_eq!(r.len(), 601);
        assert!(error_deg.abs() < 2.0, "{adapter:?}: {error_deg}°");
        // It got there within a second and a half and stayed within a few
        // degrees: at φ = 0° the twisting law oscillates most (Sec. V-C;
        // the simulation's overshoot at these defaults is 20°).
        let settled = r.t_s.iter().position(|&t| t >= 1.5).unwrap();
        for (t, (theta, reference)) in r.t_s[settled..]
            .iter()
            .zip(r.theta_rad[settled..].iter().zip(&r.ref_rad[settled..]))
        {
            assert!((theta - reference).to_degrees().abs() < 3.0, "{t} s");
        }
        // The plant agrees with what the session measured (θm ≈ θs).
        assert!((b.rig.angle_rad().to_degrees() - 60.0).abs() < 2.0);
        assert!(r.tau_cmd_nm.iter().all(|t| t.abs() <= 2.5));
        assert_eq!(b.session.stats().garbage_bytes, 0);
    }
}

#[test]
fn both_adapters_give_the_same_run_bit_for_bit() {
    let scenario = Scenario::default();
    let mut slcan = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    let mut usb = Bench::with_adapter(&scenario, AdapterKind::UsbCanA);
    run_to_completion(&mut slcan);
    run_to_completion(&mut usb);
    assert_eq!(slcan.session.recording(), usb.session.recording());
}

#[test]
fn a_run_is_deterministic() {
    let scenario = Scenario::default();
    let mut a = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    let mut b = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    run_to_completion(&mut a);
    run_to_completion(&mut b);
    assert_eq!(a.written, b.written);
    assert_eq!(
        a.session.recording().to_csv(),
        b.session.recording().to_csv()
    );
}

#[test]
fn converges_from_near_the_encoder_wrap_on_the_v235_reply_id() {
    let scenario = Scenario::default();
    let mut b = Bench::new(
        &scenario,
        RigConfig::default(),
        VirtualRigConfig {
            encoder_offset_counts: 65_500,
            reply_id_base: ReplyIdBase::SameAsCommand,
            slcan_flavor: SlcanFlavor::Canable,
            ..VirtualRigConfig::default()
        },
    );
    assert!(run_to_completion(&mut b).abs() < 2.0);
}

#[test]
fn closes_the_loop_on_a_secondary_encoder() {
    let scenario = Scenario::default();
    let feedback = FeedbackSource::secondary(8192);
    let FeedbackSource::SecondaryEncoder { id, counts_per_rev } = feedback else {
        unreachable!()
    };
    let mut b = Bench::new(
        &scenario,
        RigConfig {
            feedback,
            ..RigConfig::default()
        },
        VirtualRigConfig {
            secondary: Some(SecondaryNode { id, counts_per_rev }),
            ..VirtualRigConfig::default()
        },
    );
    let error_deg = run_to_completion(&mut b);
    assert!(error_deg.abs() < 2.0, "{error_deg}°");
    let r = b.session.recording();
    let last = r.len() - 1;
    // θs and θm differ by the cable's stretch, a small fraction of a degree.
    assert!(
        (r.theta_rad[last] - r.theta_motor_rad[last])
            .to_degrees()
            .abs()
            < 0.5
    );
}

#[test]
fn tracks_a_sine() {
    let mut scenario = Scenario::default();
    scenario.set("exp", "sine").unwrap();
    let mut b = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    run_to_completion(&mut b);
    let r = b.session.recording();
    let worst_after_1s = r
        .t_s
        .iter()
        .zip(r.theta_rad.iter().zip(&r.ref_rad))
        .filter(|(t, _)| **t >= 1.0)
        .map(|(_, (y, yd))| (y - yd).to_degrees().abs())
        .fold(0.0, f64::max);
    assert!(worst_after_1s < 5.0, "{worst_after_1s}°");
}

#[test]
fn survives_garbage_and_a_dropped_reply() {
    let scenario = Scenario::default();
    let mut b = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    b.start();
    for k in 0..600 {
        if k == 100 {
            b.rig.inject_garbage(b"\x00\xFFnoise\r");
        }
        if k == 200 {
            b.rig.drop_replies(1);
        }
        b.step();
    }
    b.step();
    assert_eq!(b.session.stop_reason(), Some(StopReason::Completed));
    assert_eq!(b.session.stats().garbage_bytes, 8);
    let r = b.session.recording();
    let last = r.len() - 1;
    assert!((r.theta_rad[last] - r.ref_rad[last]).to_degrees().abs() < 2.0);
}

#[test]
fn a_run_of_known_length_records_without_reallocating() {
    // The browser's loop must not grow its memory as it runs: the recording
    // is sized for the whole run when it starts, so no column moves.
    let scenario = Scenario::default();
    let mut b = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    b.start();
    let r = b.session.recording();
    let (at, room) = (r.t_s.as_ptr(), r.t_s.capacity());
    let (iq_at, iq_room) = (r.iq_control.as_ptr(), r.iq_control.capacity());
    assert!(room >= 601, "room for {room} rows");
    while b.session.state() == SessionState::Running {
        b.step();
    }
    let r = b.session.recording();
    assert_eq!(r.len(), 601);
    assert_eq!((r.t_s.as_ptr(), r.t_s.capacity()), (at, room));
    assert_eq!(
        (r.iq_control.as_ptr(), r.iq_control.capacity()),
        (iq_at, iq_room)
    );
}

/// A bench on SLCAN whose loop reads its angle as `read` says.
fn reading(scenario: &Scenario, read: AngleRead) -> Bench {
    Bench::new(
        scenario,
        RigConfig {
            angle_read: read,
            ..RigConfig::default()
        },
        VirtualRigConfig::default(),
    )
}

#[test]
fn the_observer_fed_the_laws_number_settles_on_a_fresh_angle_not_on_one_period_old() {
    // docs/REPRODUCTION.md: on the reply to the command before, one period
    // old, the observer fed the nominal model's acceleration (the v=2
    // default) settles the step, and fed the law's own number
    // (`obs_input=law`, today's default) it leaves the step oscillating and
    // short. Read fresh at each period's start, as the simulation reads
    // it, both settle. Today's defaults are docs/REPRODUCTION.md's
    // trend-row fit, which the one-period-old reply had kept from being the
    // defaults.
    let law = Scenario::default();
    let mut model = law.clone();
    model.set("obs_input", "model").unwrap();
    let settle = |s: &Scenario, read| {
        let mut b = reading(s, read);
        let error = run_to_completion(&mut b);
        assert_eq!(b.session.stats().late_reads, 0);
        error
    };
    assert!(settle(&model, AngleRead::Reply).abs() < 0.5);
    let reply = settle(&law, AngleRead::Reply);
    assert!(reply.abs() > 2.0, "reply: {reply}°");
    assert!(settle(&model, AngleRead::Fresh).abs() < 0.5);
    let fresh = settle(&law, AngleRead::Fresh);
    assert!(fresh.abs() < 0.5, "{fresh}°");
}

#[test]
fn the_simulation_with_a_one_period_feedback_delay_follows_the_rig_the_plain_one_does_not() {
    // The rig's law sees the reply to the command before (`meas_delay=1` in
    // the simulation's terms). Where that delay decides the run, as with the
    // observer fed the law's number, the simulation with it follows the
    // rig's recording and the one without it does not.
    let mut scenario = Scenario::default();
    scenario.set("obs_input", "law").unwrap();
    let mut b = reading(&scenario, AngleRead::Reply);
    run_to_completion(&mut b);
    // A rig row's angle is one period old: row k + 1 holds the angle at k.
    let gap = |delay| mean_gap_deg(&b, &scenario, delay, 1);
    let (plain, delayed) = (gap("0"), gap("1"));
    assert!(delayed < 2.5, "{delayed}");
    assert!(plain > 2.0 * delayed, "{plain} vs {delayed}");
}

#[test]
fn a_fresh_read_rig_follows_the_simulation_without_a_delay() {
    // Read at each period's start, the rig's angle is the sample's own, as
    // in the simulation at `meas_delay=0`: row k is the angle at row k's
    // time. With the observer fed the law's number, where a period's delay
    // decides the run, the plain simulation follows the rig's recording
    // closely and the delayed one does not.
    let mut scenario = Scenario::default();
    scenario.set("obs_input", "law").unwrap();
    let mut b = reading(&scenario, AngleRead::Fresh);
    run_to_completion(&mut b);
    let gap = |delay| mean_gap_deg(&b, &scenario, delay, 0);
    let (plain, delayed) = (gap("0"), gap("1"));
    assert!(plain < 2.5, "{plain} vs {delayed}");
    assert!(delayed > 2.0 * plain, "{delayed} vs {plain}");
}

/// The mean |θ| gap, degrees, between the rig's recording in `b` and the
/// simulation of `scenario` with `meas_delay=delay`, the rig's row
/// `k + shift` against the simulation's row k.
fn mean_gap_deg(b: &Bench, scenario: &Scenario, delay: &str, shift: usize) -> f64 {
    let r = b.session.recording();
    let mut s = scenario.clone();
    s.set("meas_delay", delay).unwrap();
    let sim = bowden_core::sim::run(&s);
    let theta = sim.column("theta_s_rad").unwrap();
    let n = theta.len().min(r.len()) - shift;
    (0..n)
        .map(|k| (r.theta_rad[k + shift] - theta[k]).to_degrees().abs())
        .sum::<f64>()
        / n as f64
}
