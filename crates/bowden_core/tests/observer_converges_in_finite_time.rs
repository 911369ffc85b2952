//! The super-twisting observer (15) recovers the velocity of a double
//! integrator in finite time, in both discretisations, at a small h; and the
//! implicit one does so at the paper's h = 5 ms without chattering.

use bowden_core::observer::{
    StoDiscretisation, SuperTwistingGains, SuperTwistingObserver, VelocityObserver,
};

/// Runs the observer on x(t) = sin(t) + 0.3 t with the true acceleration as
/// its input, and returns the last time |x̂2 − x2| ≥ δ for each δ, and the
/// final error.
fn run(disc: StoDiscretisation, h: f64, deltas: &[f64]) -> (Vec<f64>, f64) {
    // Fig. 4's gains, scaled up so that it settles within a second.
    let gains = SuperTwistingGains {
        k1: 3.0,
        k2: 2.0,
        k3: 5.0,
        k4: 10.0,
        eps: 0.5,
    };
    let mut obs = SuperTwistingObserver::new(gains, disc, 0.5);
    let mut last = vec![0.0; deltas.len()];
    let mut err = 0.0;
    let steps = (5.0 / h) as usize;
    for k in 0..=steps {
        let t = k as f64 * h;
        let v_hat = obs.observe(t.sin() + 0.3 * t);
        err = v_hat - (t.cos() + 0.3);
        for (d, l) in deltas.iter().zip(last.iter_mut()) {
            if err.abs() >= *d {
                *l = t;
            }
        }
        obs.advance(-t.sin(), h);
    }
    (last, err)
}

#[test]
fn implicit_observer_settles_in_finite_time() {
    let (t, _) = run(StoDiscretisation::Implicit, 1e-5, &[1e-2, 1e-3, 1e-4]);
    assert!(t[2] < 4.0, "{t:?}");
    assert!((t[2] - t[1]) < 0.5 * (t[1] - t[0]), "{t:?}");
}

#[test]
fn explicit_observer_settles_in_finite_time_at_small_h() {
    let (t, _) = run(StoDiscretisation::Explicit, 1e-5, &[1e-2, 1e-3, 1e-4]);
    assert!(t[2] < 4.0, "{t:?}");
    assert!((t[2] - t[1]) < 0.5 * (t[1] - t[0]), "{t:?}");
}

#[test]
fn implicit_observer_is_exact_at_5_ms() {
    // The implicit scheme's error is only the O(h) of holding the input over
    // a period: below 2·h·max|ȧ| = 0.01 for a = −sin t.
    let (_, err) = run(StoDiscretisation::Implicit, 5e-3, &[]);
    assert!(err.abs() < 0.01, "{err}");
}
