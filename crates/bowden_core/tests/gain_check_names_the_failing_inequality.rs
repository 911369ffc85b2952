//! Each inequality of (14), (16) and (19), on both sides of its boundary.

use bowden_core::gain_check::{check, disturbance_bound_rad_s2};
use bowden_core::Scenario;

fn given(lambda0: f64) -> Scenario {
    let mut s = Scenario::default();
    s.set("lambda0_src", "given").expect("a valid choice");
    s.set("lambda0", &lambda0.to_string()).expect("a valid λ0");
    s
}

fn holds(s: &Scenario, inequality: &str) -> bool {
    let g = check(s);
    g.conditions
        .iter()
        .find(|c| c.inequality == inequality)
        .unwrap_or_else(|| panic!("no condition {inequality}"))
        .holds
}

#[test]
fn theorem_1_needs_lambda1_above_lambda0() {
    assert!(holds(&given(3.9), "λ1 > λ0"));
    assert!(!holds(&given(4.1), "λ1 > λ0"));
}

#[test]
fn thirteen_needs_lambda2_above_lambda1() {
    let mut s = given(0.1);
    assert!(holds(&s, "λ2 > λ1"));
    s.set("l2", "3").unwrap();
    assert!(!holds(&s, "λ2 > λ1"));
}

#[test]
fn sixteen_bounds_epsilon_and_ties_alpha_to_it() {
    let mut s = given(0.1);
    assert!(holds(&s, "α = 1 − ε"));
    s.set("eps", "0.6").unwrap();
    assert!(!holds(&s, "α = 1 − ε"));
    s.set("alpha", "0.4").unwrap();
    assert!(holds(&s, "α = 1 − ε"));
    assert!(holds(&s, "ε ≥ 1/2") && holds(&s, "2/3 ≥ ε"));
}

#[test]
fn nineteen_k2_above_one() {
    let mut s = given(0.1);
    assert!(holds(&s, "k2 > 1"));
    s.set("k2", "1").unwrap();
    assert!(!holds(&s, "k2 > 1"));
}

#[test]
fn nineteen_k3_bounds_both_sides() {
    // k3 > λ0 k1 / k2 = λ0 · 950/60: the boundary is λ0 = 12·60/950 = 0.7579.
    assert!(holds(&given(0.75), "k3 > λ0·k1/k2"));
    let s = given(0.77);
    assert!(!holds(&s, "k3 > λ0·k1/k2"));
    let failure = check(&s).first_failure().cloned().unwrap();
    assert_eq!(failure.equation, "(19)");
    assert_eq!(failure.detail, "12 > 12.1917 fails");
    // k3 > λ0 (λ0 + k2) / k1: with k1 = 10, λ0 = 1.5: 1.5 · 61.5 / 10 = 9.225.
    let mut s = given(1.5);
    s.set("k1", "10").unwrap();
    assert!(holds(&s, "k3 > λ0(λ0 + k2)/k1"));
    s.set("k3", "9").unwrap();
    assert!(!holds(&s, "k3 > λ0(λ0 + k2)/k1"));
}

#[test]
fn nineteen_k4_bound() {
    // k4 > λ0 (λ0 + k2) / k2: λ0 = 100 gives 100 · 160 / 60 = 266.7.
    let mut s = given(100.0);
    assert!(holds(&s, "k4 > λ0(λ0 + k2)/k2"));
    s.set("k4", "266").unwrap();
    assert!(!holds(&s, "k4 > λ0(λ0 + k2)/k2"));
}

#[test]
fn derived_lambda0_is_the_fig2_bound_in_the_observers_units() {
    // The version-1 plant has the paper's friction alone: Fig. 2's
    // F0 (e^{μφ} − 1) r_m / I with F0 = 1 N, μ = 0.1, φ = 360°.
    let mut s = Scenario::defaults_of("1");
    s.set("phi_deg", "360").unwrap();
    let bound = disturbance_bound_rad_s2(&s);
    let gain = (0.1 * std::f64::consts::TAU).exp();
    let fig2 = 1.0 * (gain - 1.0) * 0.032 / (4.7e-5 + 0.013 * gain);
    assert!(
        (bound - fig2).abs() < 1e-12 && (bound - 1.146).abs() < 1e-3,
        "{bound}"
    );
    let deg = check(&s);
    assert!((deg.lambda0 - bound.to_degrees()).abs() < 1e-9);
    s.set("gain_units", "rad").unwrap();
    let rad = check(&s);
    assert!((rad.lambda0 - bound).abs() < 1e-12);
    // The paper's gains admit λ0 < 0.758 only: at 360° (19) fails on k3.
    assert_eq!(
        rad.first_failure().map(|c| c.inequality),
        Some("k3 > λ0·k1/k2")
    );
}

#[test]
fn derived_lambda0_counts_the_calibrated_plants_whole_friction_at_rest() {
    // At the calibrated defaults the bound is the rest friction over I: the
    // F0 term, the pretension that rubs and the bend-independent Coulomb.
    let mut s = Scenario::default();
    s.set("phi_deg", "180").unwrap();
    let gain = (0.1 * std::f64::consts::PI).exp();
    let friction = s.f0_n * (gain - 1.0) * s.rm_m
        + (1.0 - 1.0 / gain) * s.pre_friction * 2.0 * s.pretension_n * s.rs_m
        + s.coulomb0_nm;
    let inertia = s.im_kgm2 + s.is_kgm2 * gain;
    let bound = disturbance_bound_rad_s2(&s);
    assert!((bound - friction / inertia).abs() < 1e-12, "{bound}");
    assert!(
        bound > 10.0,
        "{bound}: the calibrated friction is far above Fig. 2's"
    );
}

#[test]
fn the_explicit_observers_pole_radius_matches_its_closed_form() {
    use bowden_core::gain_check::explicit_observer_radius;
    // The paper's k2 = 60, k4 = 3400 at 5 ms: a1 = −1.7, a0 = 0.785, complex
    // poles of modulus √0.785.
    let rho = explicit_observer_radius(60.0, 3400.0, 0.005);
    assert!((rho - 0.785f64.sqrt()).abs() < 1e-12, "{rho}");
    // Real poles: k2 = 380 gives z² + 0.1 z − 0.815 = 0, roots (−0.1 ± √3.27)/2.
    let rho = explicit_observer_radius(380.0, 3400.0, 0.005);
    assert!((rho - (0.1 + 3.27f64.sqrt()) / 2.0).abs() < 1e-12, "{rho}");
}

#[test]
fn gains_whose_explicit_observer_diverges_fail_the_gain_check_and_do_diverge() {
    use bowden_core::observer::{
        StoDiscretisation, SuperTwistingGains, SuperTwistingObserver, VelocityObserver,
    };
    let h = 0.005;
    // On either side of the boundary (k2·h = 2 with the paper's k4), the
    // linear observer alone (k1 = k3 = 0), from an output error of 1 unit.
    for (k2, diverges) in [(380.0, false), (420.0, true)] {
        let gains = SuperTwistingGains {
            k1: 0.0,
            k2,
            k3: 0.0,
            k4: 3400.0,
            eps: 0.5,
        };
        let mut o = SuperTwistingObserver::new(gains, StoDiscretisation::Explicit, 0.0);
        let mut v = 0.0;
        for _ in 0..400 {
            v = o.observe(1.0);
            o.advance(0.0, h);
        }
        assert_eq!(
            !v.is_finite() || v.abs() > 1e6,
            diverges,
            "k2 = {k2}: x̂2 = {v}"
        );
        let mut s = Scenario::default();
        s.set("obs", "sto_explicit").unwrap();
        s.set("k2", &k2.to_string()).unwrap();
        let report = check(&s);
        let c = report
            .conditions
            .iter()
            .find(|c| c.equation == "(15)")
            .expect("the explicit scheme's condition");
        assert_eq!(c.holds, !diverges, "{}", c.detail);
    }
    // The gains: k2 = 20000 fails it, by far; the implicit scheme
    // has no such condition.
    let s = bowden_core::link::decode("v=1&k2=20000").unwrap();
    let report = check(&s);
    let c = report
        .conditions
        .iter()
        .find(|c| c.equation == "(15)")
        .unwrap();
    assert!(!c.holds);
    assert!(c.detail.starts_with("98.9"), "{}", c.detail);
    let mut s = s;
    s.set("obs", "sto_implicit").unwrap();
    assert!(check(&s).conditions.iter().all(|c| c.equation != "(15)"));
}
