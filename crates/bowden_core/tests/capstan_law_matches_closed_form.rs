//! The capstan law (1), its inverse (5), the effective inertia (8) and the
//! disturbance of Fig. 2 against hand-computed values.

use bowden_core::plant::friction::{
    capstan_in, capstan_out, disturbance_w, effective_inertia, friction_step, stribeck,
    stribeck_cut,
};
use std::f64::consts::PI;

#[test]
fn capstan_output_tension_at_the_papers_angles() {
    // μ = 0.1, F_in = 50 N, F0 = 1 N: F_out = (F_in + F0) e^{−μφ} − F0.
    for (phi_deg, k) in [
        (0.0, 1.0),
        (90.0, 0.854_635_999),
        (180.0, 0.730_402_691),
        (360.0, 0.533_488_091),
    ] {
        let phi = phi_deg * PI / 180.0;
        let out = capstan_out(50.0, 0.1, phi, 1.0);
        assert!((out - (51.0 * k - 1.0)).abs() < 1e-5, "{phi_deg}: {out}");
    }
}

#[test]
fn capstan_inverse_undoes_the_law() {
    for &phi in &[0.0, 1.0, PI, 2.0 * PI, 4.0 * PI] {
        for &mu in &[0.0, 0.05, 0.1, 0.3] {
            let f_in = capstan_in(20.0, mu, phi, 1.5);
            let back = capstan_out(f_in, mu, phi, 1.5);
            assert!((back - 20.0).abs() < 1e-9, "φ {phi} μ {mu}: {back}");
        }
    }
}

#[test]
fn effective_inertia_and_disturbance_of_fig2() {
    // (8) at φ = 360°, μ = 0.1: I = 4.7e-5 + 1.3e-2 · e^{0.2π}.
    let phi = 2.0 * PI;
    let i = effective_inertia(4.7e-5, 1.3e-2, 0.032, 0.032, 0.1, phi);
    let gain = (0.2 * PI).exp();
    assert!((i - (4.7e-5 + 1.3e-2 * gain)).abs() < 1e-15);
    // |w| = F0 (e^{μφ} − 1) r_m / I ≈ 1.146 rad/s².
    let w = disturbance_w(1.0, 0.1, phi, 0.032, i);
    assert!((w - (gain - 1.0) * 0.032 / i).abs() < 1e-12);
    assert!((w - 1.146).abs() < 1e-3, "{w}");
    // No bend, no disturbance.
    assert_eq!(disturbance_w(1.0, 0.1, 0.0, 0.032, i), 0.0);
}

#[test]
fn stribeck_falls_from_breakaway_to_coulomb() {
    // ω_St = 0.02 rad/s, given as 1/ω_St.
    let (per, cut) = (1.0 / 0.02, stribeck_cut(1.3));
    assert_eq!(stribeck(1.0, 1.3, per, cut, 0.0), 1.3);
    assert!((stribeck(1.0, 1.3, per, cut, 0.02) - (1.0 + 0.3 * (-1.0f64).exp())).abs() < 1e-12);
    assert!((stribeck(1.0, 1.3, per, cut, -0.04) - (1.0 + 0.3 * (-4.0f64).exp())).abs() < 1e-12);
    assert!((stribeck(1.0, 1.3, per, cut, 1.0) - 1.0).abs() < 1e-12);
}

#[test]
fn past_the_cut_the_stribeck_hump_does_not_reach_the_last_bit() {
    // The shortcut returns Tc exactly where computing the hump would have
    // given Tc too: for a sweep of levels, ratios and speeds just past the
    // cut, the full sum rounds to Tc.
    for ratio in [1.05, 1.3, 1.453, 2.0, 3.0] {
        let cut = stribeck_cut(ratio);
        for i in 0..2000 {
            let coulomb = 0.001 + f64::from(i) * 0.0013;
            let breakaway = ratio * coulomb;
            for dy in [0.0, 1e-9, 0.5, 10.0] {
                let y = cut + dy;
                let full = coulomb + (breakaway - coulomb) * bowden_core::math::exp_neg(y);
                assert_eq!(
                    full.to_bits(),
                    coulomb.to_bits(),
                    "ratio {ratio}, Tc {coulomb}, y {y}"
                );
            }
        }
    }
}

#[test]
fn set_valued_friction_sticks_below_breakaway_and_slides_above() {
    assert_eq!(friction_step(1.29, 1.0, 1.3, 1.0), 0.0);
    assert_eq!(friction_step(-1.29, 1.0, 1.3, 1.0), 0.0);
    assert_eq!(friction_step(2.0, 4.0, 1.3, 1.0), 0.25);
    assert_eq!(friction_step(-2.0, 4.0, 1.3, 1.0), -0.25);
}
