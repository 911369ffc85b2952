//! The modified twisting law (13) on the pure double integrator converges in
//! finite time, not just asymptotically.
//!
//! The test measures the last time |x1| exceeds a tolerance δ, for δ = 1e-3,
//! 1e-6, 1e-9. Under an exponentially stable law, each factor 1000 in δ costs
//! the same extra time (ln 1000 / rate). Under a finite-time law with
//! homogeneity degree α − 1, the error near the settling time T* shrinks like
//! (T* − t)^((2−α)/(1−α)), so the increments shrink geometrically and the
//! times accumulate at T*.

use bowden_core::controller::{Twisting, TwistingGains};

/// The integration step, s.
const DT: f64 = 1e-5;

/// Last time |x1| ≥ δ for each δ, on x1'' = u with exact state feedback,
/// from x1 = −1 at rest, integrated exactly for a held u over 10 µs.
fn last_exceedances(gains: TwistingGains, deltas: &[f64]) -> Vec<f64> {
    let controller = Twisting::new(gains);
    let (mut x1, mut x2) = (-1.0_f64, 0.0_f64);
    let mut last = vec![0.0; deltas.len()];
    for k in 0..1_000_000 {
        let t = k as f64 * DT;
        for (d, l) in deltas.iter().zip(last.iter_mut()) {
            if x1.abs() >= *d {
                *l = t;
            }
        }
        let u = controller.u(x2, x1);
        x1 += DT * (x2 + 0.5 * u * DT);
        x2 += DT * u;
    }
    last
}

#[test]
fn twisting_settles_in_finite_time_on_double_integrator() {
    // Fig. 3's gains.
    let gains = TwistingGains {
        lambda1: 1.0,
        lambda2: 2.0,
        alpha: 0.5,
    };
    let t = last_exceedances(gains, &[1e-3, 1e-6, 1e-9]);
    let first = t[1] - t[0];
    let second = t[2] - t[1];
    assert!(t[2] < 9.0, "not settled to 1e-9 within 9 s: {t:?}");
    // The 1e-9 band is crossed many steps after the 1e-6 one: the shrinking
    // below is measured, not the two bands passed within one step.
    assert!(first > 0.0 && second > 100.0 * DT, "{t:?}");
    assert!(
        second < 0.3 * first,
        "increments do not shrink as for finite-time convergence: {t:?}"
    );
}

#[test]
fn linear_law_is_not_finite_time_by_the_same_measure() {
    // α → 1 is the linear PD law u = −λ1 x2 − λ2 x1, poles −4 and −8:
    // exponential, so the increments stay equal. This checks that the
    // measure tells them apart.
    let gains = TwistingGains {
        lambda1: 12.0,
        lambda2: 32.0,
        alpha: 1.0,
    };
    let t = last_exceedances(gains, &[1e-3, 1e-6, 1e-9]);
    let ratio = (t[2] - t[1]) / (t[1] - t[0]);
    assert!((ratio - 1.0).abs() < 0.1, "{t:?}");
}
