//! The identifier (bounded Levenberg–Marquardt) recovers parameters of known
//! closed forms, keeps every value within its bounds, and names bad bounds.

mod common;

use bowden_core::identify::{fit, Bounded, FitError, FitOptions};

#[test]
fn the_capstan_law_gives_back_its_mu_and_f0() {
    let fit = common::golden::capstan_fit();
    // Exact data: the fit lands on μ = 0.12 and F0 = 3 N to the solver's tolerance.
    assert!((fit.values[0] - 0.12).abs() < 1e-9, "{:?}", fit.values);
    assert!((fit.values[1] - 3.0).abs() < 1e-7, "{:?}", fit.values);
    assert!(
        fit.cost < 1e-16 && fit.cost < fit.start_cost,
        "{}",
        fit.cost
    );
    assert_eq!(fit.at_bound, vec![false, false]);
}

#[test]
fn a_first_order_step_gives_back_its_gain_and_time_constant() {
    // y = K (1 − e^{−t/T}) sampled every 10 ms, K = 60, T = 0.15 s, with T on a log scale.
    let t: Vec<f64> = (0..100).map(|i| f64::from(i) * 0.01).collect();
    let y: Vec<f64> = t.iter().map(|t| 60.0 * (1.0 - (-t / 0.15).exp())).collect();
    let f = fit(
        &[
            Bounded::linear("K", 0.0, 100.0),
            Bounded::log("T", 0.001, 10.0),
        ],
        &[30.0, 1.0],
        FitOptions::default(),
        |p| {
            t.iter()
                .zip(&y)
                .map(|(t, y)| p[0] * (1.0 - libm::exp(-t / p[1])) - y)
                .collect()
        },
    )
    .expect("valid bounds");
    assert!((f.values[0] - 60.0).abs() < 1e-6, "{:?}", f.values);
    assert!((f.values[1] - 0.15).abs() < 1e-8, "{:?}", f.values);
}

#[test]
fn an_optimum_beyond_a_bound_ends_on_that_bound() {
    // The cost (a − 5)² + (b + 1)² is least at a = 5, b = −1; the bounds
    // allow a ≤ 2 and b ≥ 0, so the fit ends at (2, 0), flagged.
    let f = fit(
        &[
            Bounded::linear("a", 0.0, 2.0),
            Bounded::linear("b", 0.0, 1.0),
        ],
        &[1.0, 0.5],
        FitOptions::default(),
        |p| vec![p[0] - 5.0, p[1] + 1.0],
    )
    .expect("valid bounds");
    assert!(
        f.values[0] <= 2.0 && f.values[0] > 2.0 - 1e-6,
        "{:?}",
        f.values
    );
    assert!(f.values[1] >= 0.0 && f.values[1] < 1e-6, "{:?}", f.values);
    assert_eq!(f.at_bound, vec![true, true]);
}

#[test]
fn bad_bounds_and_starts_are_named() {
    let r = |_: &[f64]| vec![0.0];
    let message = |params: &[Bounded], start: &[f64]| {
        fit(params, start, FitOptions::default(), r)
            .err()
            .map(|e| e.to_string())
    };
    assert_eq!(
        message(&[Bounded::linear("mu", 0.3, 0.1)], &[0.2]).as_deref(),
        Some("`mu`: the bounds 0.3:0.1 are inverted or empty; allowed: LO < HI")
    );
    assert_eq!(
        message(&[Bounded::linear("mu", 0.1, 0.1)], &[0.1]).as_deref(),
        Some("`mu`: the bounds 0.1:0.1 are inverted or empty; allowed: LO < HI")
    );
    assert_eq!(
        message(&[Bounded::log("stribeck_rad_s", 0.0, 1.0)], &[0.5]).as_deref(),
        Some("`stribeck_rad_s`: the lower bound 0 is not positive, and this parameter is fitted on a log scale; allowed: 0 < LO < HI")
    );
    assert_eq!(
        message(&[Bounded::linear("f0_n", 0.0, 10.0)], &[12.0]).as_deref(),
        Some("`f0_n`: the starting value 12 is outside the bounds; allowed: 0 to 10")
    );
    assert_eq!(
        message(&[Bounded::linear("f0_n", f64::NAN, 10.0)], &[1.0]).as_deref(),
        Some("`f0_n`: a bound is not a finite number; allowed: finite LO < HI")
    );
    assert_eq!(
        fit(&[], &[], FitOptions::default(), r).err(),
        Some(FitError::NoParameters)
    );
    let nan = fit(
        &[Bounded::linear("a", 0.0, 1.0)],
        &[0.5],
        FitOptions::default(),
        |_| vec![1.0, f64::NAN],
    );
    assert_eq!(nan.err(), Some(FitError::NonFiniteStart { index: 1 }));
}

#[test]
fn every_value_the_residuals_see_is_within_its_bounds() {
    let seen = core::cell::RefCell::new(Vec::new());
    let params = [
        Bounded::linear("a", -1.0, 1.0),
        Bounded::log("b", 1e-3, 1e3),
    ];
    fit(&params, &[0.0, 1.0], FitOptions::default(), |p| {
        seen.borrow_mut().push(p.to_vec());
        // Pulls a far below −1 and b far above 1e3.
        vec![p[0] + 100.0, libm::log(p[1]) - 50.0]
    })
    .expect("valid bounds");
    for p in seen.borrow().iter() {
        assert!(
            (-1.0..=1.0).contains(&p[0]) && (1e-3..=1e3).contains(&p[1]),
            "{p:?}"
        );
    }
}
