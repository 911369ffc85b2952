//! At rest the twisting law and its observer form a loop the plant does not
//! enter: the explicit scheme's 2-cycle, made a torque by the inertia the
//! linearisation (11) assumes. This is the argument behind the
//! `tw_joule_360` trend's reason, checked against the simulation.
#![cfg(not(target_arch = "wasm32"))]

use bowden_core::sim::run;
use bowden_core::table1::{rest_cycle, scenario, PAPER};
use bowden_core::{ControllerKind, Scenario};

/// The rms of the commanded torque over the run's last 1.5 s, and how far
/// the joint moves in it.
fn resting(s: &Scenario) -> (f64, f64) {
    let t = run(s);
    let from = t.t_s.iter().position(|t| *t >= 1.5).unwrap();
    let tau = &t.tau_nm[from..];
    let theta = &t.theta_s_rad[from..];
    let rms = (tau.iter().map(|x| x * x).sum::<f64>() / tau.len() as f64).sqrt();
    let span = theta.iter().cloned().fold(f64::MIN, f64::max)
        - theta.iter().cloned().fold(f64::MAX, f64::min);
    (rms, span.to_degrees())
}

#[test]
fn at_rest_the_simulated_torque_is_the_loop_alone() {
    let base = Scenario::default();
    for phi in [0.0, 360.0] {
        let mut s = scenario(&base, ControllerKind::Twisting, phi);
        if phi == 0.0 {
            // A straight sheath barely holds the joint; more bearing
            // friction makes it rest, which is all the loop needs.
            s.set("coulomb0_nm", "0.5").unwrap();
        }
        let (sim, span) = resting(&s);
        let alone = rest_cycle(&base, phi).tau_rms_nm;
        eprintln!(
            "phi {phi}: simulated {sim:.4} N·m rms (joint moves {span:.3}°), loop alone {alone:.4}"
        );
        assert!(span < 0.2, "the joint rests at {phi}°: it moves {span}°");
        // The joint's moves of a count or two, the encoder's noise and the
        // sample jitter add a little to the loop's own cycle; they do not
        // take it away.
        let ratio = sim / alone;
        assert!(
            (0.98..1.15).contains(&ratio),
            "at {phi}°: simulated {sim}, loop alone {alone}"
        );
    }
}

#[test]
fn the_rest_cycle_grows_with_phi_ref_only_as_the_assumed_inertia() {
    let base = Scenario::default();
    let inertia = |phi: f64| {
        let s = scenario(&base, ControllerKind::Twisting, phi);
        bowden_core::controller::NominalModel::from_scenario(&s).inertia_kgm2
    };
    let c0 = rest_cycle(&base, 0.0);
    for phi in [90.0, 180.0, 360.0] {
        let c = rest_cycle(&base, phi);
        // The same velocity cycle at every bend…
        assert!(
            (c.vel_rms_deg_s / c0.vel_rms_deg_s - 1.0).abs() < 1e-9,
            "{phi}°"
        );
        // …and a torque in proportion to I(φ_ref).
        let want = inertia(phi) / inertia(0.0);
        let got = c.tau_rms_nm / c0.tau_rms_nm;
        assert!(
            (got / want - 1.0).abs() < 1e-9,
            "{phi}°: {got} against {want}"
        );
    }
    // With φ_ref fixed, the bend does not reach the loop at all.
    let mut fixed = base.clone();
    fixed.set("phi_ref_src", "given").unwrap();
    assert_eq!(rest_cycle(&fixed, 0.0), rest_cycle(&fixed, 360.0));
}

#[test]
fn the_rest_cycle_at_360_outdraws_the_papers_whole_twisting_run_at_0() {
    // The paper's twisting Joule at 0° is 3,175 A²·ms. At 360° the loop at
    // rest draws more than that in 2 s, so the paper's trend (least at 360°)
    // and its 0° cell cannot both hold under its gains.
    let base = Scenario::default();
    let amps = rest_cycle(&base, 360.0).tau_rms_nm / (base.kt_nm_per_a * base.gear);
    let two_seconds = amps * amps * 2.0 * 1e3;
    assert!(two_seconds > PAPER[0].joule_ma2s[0], "{two_seconds} A²·ms");
}
