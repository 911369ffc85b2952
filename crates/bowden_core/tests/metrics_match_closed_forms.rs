//! Each metric on a signal whose value is known in closed form.

use bowden_core::metrics::{
    itae, joule, max_delay, mean_abs_error, overshoot, rise_time, sigma_of_increments,
    steady_state_error,
};

fn samples(h: f64, dur: f64) -> Vec<f64> {
    (0..=(dur / h).round() as usize)
        .map(|k| k as f64 * h)
        .collect()
}

#[test]
fn itae_of_a_first_order_step_matches_the_closed_form() {
    // e(t) = e^{−t/τ}: ∫₀ᵀ t e^{−t/τ} dt = τ² (1 − e^{−T/τ} (1 + T/τ)).
    let (tau, dur) = (0.1_f64, 3.0_f64);
    let t = samples(1e-4, dur);
    let e: Vec<f64> = t.iter().map(|t| (-t / tau).exp()).collect();
    let exact = tau * tau * (1.0 - (-dur / tau).exp() * (1.0 + dur / tau));
    let got = itae(&t, &e);
    assert!(
        (got - exact).abs() < 1e-8 * exact.max(1.0),
        "{got} vs {exact}"
    );
}

#[test]
fn rise_time_of_a_first_order_step_is_tau_ln_9() {
    let tau = 0.05_f64;
    let t = samples(1e-4, 1.0);
    let y: Vec<f64> = t.iter().map(|t| 60.0 * (1.0 - (-t / tau).exp())).collect();
    let got = rise_time(&t, &y, 0.0, 60.0).unwrap();
    assert!((got - tau * 9f64.ln()).abs() < 1e-6, "{got}");
    // Never reaching 90 % means no rise time.
    assert_eq!(rise_time(&t, &y, 0.0, 120.0), None);
}

#[test]
fn overshoot_of_a_second_order_step_matches_exp_of_minus_zeta_pi() {
    // Underdamped unit step: peak overshoot = exp(−ζπ / √(1 − ζ²)).
    let (zeta, wn) = (0.3_f64, 20.0_f64);
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let phi = (1.0 - zeta * zeta).sqrt().atan2(zeta);
    let t = samples(1e-5, 2.0);
    let y: Vec<f64> = t
        .iter()
        .map(|t| 1.0 - (-zeta * wn * t).exp() * (wd * t + phi).sin() / (1.0 - zeta * zeta).sqrt())
        .collect();
    let exact = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    let got = overshoot(&y, 0.0, 1.0);
    assert!((got - exact).abs() < 1e-6, "{got} vs {exact}");
    // A step down overshoots below the target.
    let down: Vec<f64> = y.iter().map(|v| -v).collect();
    assert!((overshoot(&down, 0.0, -1.0) - exact).abs() < 1e-6);
}

#[test]
fn steady_state_error_averages_the_tail() {
    // y − r = 0.2 on the last 10 % of the samples, 5 before it.
    let r = vec![60.0; 100];
    let mut y = vec![65.0; 100];
    for v in &mut y[90..] {
        *v = 60.2;
    }
    let got = steady_state_error(&y, &r, 0.1);
    assert!((got - 0.2).abs() < 1e-12, "{got}");
}

#[test]
fn joule_of_a_held_current_is_i_squared_t() {
    // 0.5 A held for 2 s: 0.5 A²·s; the last sample is not held.
    let t = samples(0.005, 2.0);
    let i = vec![0.5; t.len()];
    assert!((joule(&t, &i) - 0.5).abs() < 1e-12);
    // A current that is held at 1 A for the first half only: 1 A²·s.
    let i: Vec<f64> = t
        .iter()
        .map(|t| if *t < 1.0 - 1e-9 { 1.0 } else { 0.0 })
        .collect();
    assert!((joule(&t, &i) - 1.0).abs() < 1e-9);
}

#[test]
fn sigma_of_increments_is_the_population_deviation_of_the_differences() {
    // A ramp plus an alternating ±a/2 ripple: increments slope ± a, σ = a.
    let a = 3.0;
    let v: Vec<f64> = (0..1001)
        .map(|k| 0.2 * k as f64 + if k % 2 == 0 { a / 2.0 } else { -a / 2.0 })
        .collect();
    assert!((sigma_of_increments(&v) - a).abs() < 1e-9);
    assert_eq!(sigma_of_increments(&[1.0]), 0.0);
}

#[test]
fn mean_abs_error_of_a_sine_error_is_two_a_over_pi() {
    // e = A sin(2π t) over whole periods: mean |e| = 2A/π.
    let t = samples(1e-4, 3.0);
    let r = vec![0.0; t.len()];
    let y: Vec<f64> = t
        .iter()
        .map(|t| 0.7 * (2.0 * std::f64::consts::PI * t).sin())
        .collect();
    let got = mean_abs_error(&t, &y, &r, 1.0).unwrap();
    assert!(
        (got - 2.0 * 0.7 / std::f64::consts::PI).abs() < 1e-4,
        "{got}"
    );
}

#[test]
fn max_delay_of_a_shifted_sine_is_the_shift() {
    let (w, d) = (2.0 * std::f64::consts::PI, 0.037);
    let t = samples(1e-4, 4.0);
    let r: Vec<f64> = t.iter().map(|t| (w * t).sin()).collect();
    let y: Vec<f64> = t.iter().map(|t| (w * (t - d)).sin()).collect();
    let got = max_delay(&t, &y, &r, 1.0).unwrap();
    assert!((got - d).abs() < 1e-6, "{got}");
}

#[test]
fn a_response_that_leads_by_a_hair_has_a_tiny_negative_delay_not_a_period() {
    // Falling crossings (t = k + ½) early by 2 ms, rising ones (t = k) late
    // by 1 ms; the shift changes at the peaks, away from any crossing. The
    // largest delay is the 1 ms lag: pairing each reference crossing with
    // the response's next one made the early ones a whole period (1 s) late.
    let w = 2.0 * std::f64::consts::PI;
    let t = samples(1e-4, 4.0);
    let r: Vec<f64> = t.iter().map(|t| (w * t).sin()).collect();
    let shift = |t: f64| {
        if (0.25..0.75).contains(&(t % 1.0)) {
            -0.002
        } else {
            0.001
        }
    };
    let y: Vec<f64> = t.iter().map(|&t| (w * (t - shift(t))).sin()).collect();
    let got = max_delay(&t, &y, &r, 1.0).unwrap();
    assert!((got - 0.001).abs() < 1e-5, "{got}");
    let all_lead: Vec<f64> = t.iter().map(|t| (w * (t + 0.002)).sin()).collect();
    let lead = max_delay(&t, &all_lead, &r, 1.0).unwrap();
    assert!((lead + 0.002).abs() < 1e-6, "{lead}");
}
