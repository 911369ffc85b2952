//! A recording made on the rig, as the page's "Identify" takes it: the
//! virtual rig (the rigid plant with known friction) driven through the
//! session at the times a loop really ticks, its CSV read by the core's
//! identifier with what an experimenter knows of it. The identifier
//! recovers μ, F0 and the viscous terms, with periods as even as a
//! simulation's and with a Linux loop's jitter on the stamps, whichever
//! way the loop read its angle: fresh at each period's start, or from the
//! reply to the command before. (The CSV says which; read with a reply's
//! angle at its own row's time, one period late, the inertia went to its
//! lower bound and b0 to zero.)

mod common;

use bowden_core::ident::{identify, parse_csv, DEFAULT_FIT};
use bowden_core::link;
use bowden_rig::{AngleRead, RigConfig, SessionState, VirtualRigConfig};
use common::Bench;

/// The truth the virtual rig runs with: every value away from its default.
const TRUTH: &str = "mu=0.15&f0_n=8&visc0_nms_per_rad=0.01&visc1_nms_per_rad=0.02";

/// What the identifier is told of a recording: everything but the friction.
fn told(phi: u32) -> String {
    format!("v=2&model=rigid&exp=ident&dur_s=17&jitter_ms=0&phi_deg={phi}")
}

/// The recording's CSV of an `exp=ident` run at `phi` on the virtual rig,
/// each period `h + jitter(k)` after the last.
fn rig_recording(phi: u32, read: AngleRead, jitter: impl Fn(usize) -> f64) -> String {
    let scenario = link::decode(&format!("{}&{TRUTH}", told(phi))).unwrap();
    let config = RigConfig {
        angle_read: read,
        ..RigConfig::default()
    };
    let mut b = Bench::new(&scenario, config, VirtualRigConfig::default());
    b.arm();
    b.session.start(b.now).unwrap();
    b.pump();
    let mut k = 0;
    while b.session.state() == SessionState::Running {
        k += 1;
        b.now += b.h + jitter(k);
        b.session.tick(b.now);
        b.pump();
    }
    assert!(
        b.session.recording().len() > 3000,
        "{:?}",
        b.session.stop_reason()
    );
    assert_eq!(b.session.stats().late_reads, 0);
    b.session.recording().to_csv()
}

/// Identifies the recordings at 90° and 270° and checks each term.
fn recovers(read: AngleRead, jitter: impl Fn(usize) -> f64 + Copy) {
    let runs: Vec<_> = [90, 270]
        .into_iter()
        .map(|phi| {
            let data = parse_csv("rig.csv", &rig_recording(phi, read, jitter)).unwrap();
            ("rig.csv", data, link::decode(&told(phi)).unwrap())
        })
        .collect();
    let id = identify(&runs, &DEFAULT_FIT).unwrap();
    let get = |k: &str| id.params.iter().find(|(key, _)| key == k).unwrap().1;
    for (key, truth) in [
        ("mu", 0.15),
        ("f0_n", 8.0),
        ("visc0_nms_per_rad", 0.01),
        ("visc1_nms_per_rad", 0.02),
    ] {
        let got = get(key);
        assert!(
            (got - truth).abs() <= 0.1 * truth,
            "{key}: {got} against {truth} ({:?})",
            id.params
        );
    }
}

#[test]
fn an_even_rig_recording_recovers_the_friction_within_ten_percent() {
    recovers(AngleRead::Fresh, |_| 0.0);
}

#[test]
fn an_even_rig_recording_on_one_period_old_replies_recovers_the_friction_within_ten_percent() {
    recovers(AngleRead::Reply, |_| 0.0);
}

#[test]
fn a_rig_recording_with_a_loops_jitter_recovers_the_friction_within_ten_percent() {
    // Up to ±1.5 ms a period, a deterministic pseudo-random sequence; the
    // stamps are the times the periods really ran.
    recovers(AngleRead::Fresh, |k| {
        let x = (k as u64)
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.003
    });
}
