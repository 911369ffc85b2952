//! Fig. 2 marks the run's own φ and μ on the curve of its μ.

use bowden_core::figures::{fig2, fig2_marker};
use bowden_core::Scenario;

#[test]
fn the_fig2_marker_lies_on_the_curve_of_its_own_mu() {
    let s = Scenario {
        mu: 0.15,
        phi_deg: 90.0,
        ..Default::default()
    };
    let fig = fig2(&s);
    let phis = fig.column("phi_deg").unwrap();
    let curve = fig.column("w_mu_0.15_rad_s2").unwrap();
    let i = phis.iter().position(|&p| p == 90.0).unwrap();
    assert_eq!(fig2_marker(&s), (90.0, curve[i]));
}

#[test]
fn a_straight_sheath_sits_at_zero_disturbance() {
    // The capstan law: e^{μ·0} − 1 = 0, so w = 0 at φ = 0 for any μ.
    let s = Scenario::default();
    assert_eq!(fig2_marker(&s).1, 0.0);
}
