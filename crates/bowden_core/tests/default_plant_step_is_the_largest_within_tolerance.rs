//! The default plant sub-step (`plant_dt_ms`) is chosen by accuracy: for
//! each model, the largest of the candidate steps whose Table I stays within
//! a stated tolerance of the same table at a ten times finer step; the one
//! default all models share is the smallest of these, the strictest model's
//! (docs/BENCHMARKS.md, "The plant's sub-step, chosen by accuracy").
//!
//! The tolerance, stated before the data:
//! - every metric of every one of the 12 cells is compared as the mean over
//!   the noise seeds 1–8 (the encoder's noise and the sample-time jitter
//!   move a cell that ends in stiction by more than any step does, so one
//!   seed cannot tell a step's error from the noise's);
//! - a difference counts only when it exceeds three standard errors of the
//!   two means (the noise cannot explain it);
//! - and then it must stay within [`ANGLE_TOL_DEG`] for the angles (the
//!   steady-state error and the overshoot) and within [`RELATIVE_TOL`] of
//!   the finer step's value for the rest (rise time, ITAE, Joule, σ of the
//!   observer and of the backward difference).

use bowden_core::figures::PAPER_PHIS_DEG;
use bowden_core::link;
use bowden_core::metrics::Metrics;
use bowden_core::params::ParamKind;
use bowden_core::params::ParamSpec;
use bowden_core::table1::{cell, CONTROLLERS};
use bowden_core::Scenario;

/// The angles' tolerance, deg.
const ANGLE_TOL_DEG: f64 = 0.5;
/// The other metrics' tolerance, relative to the finer step's mean.
const RELATIVE_TOL: f64 = 0.05;
/// The noise seeds each mean is taken over.
const SEEDS: std::ops::RangeInclusive<u32> = 1..=8;
/// The candidate steps, ms, largest first. Each is compared with a tenth of
/// itself, which the table allows down to 0.1 ms (0.01 ms is its finest).
const CANDIDATES_MS: [f64; 4] = [1.0, 0.5, 0.2, 0.1];

/// Each metric of a cell: its name, its value and whether it is an angle.
type Values = [(&'static str, f64, bool); 7];

/// Each metric of a cell, with whether it is an angle.
fn values(m: &Metrics) -> Values {
    [
        ("sse_deg", m.sse_deg.unwrap_or(f64::NAN), true),
        ("overshoot_deg", m.overshoot_deg.unwrap_or(f64::NAN), true),
        ("rise_time_s", m.rise_time_s.unwrap_or(f64::NAN), false),
        ("itae_deg_s", m.itae_deg_s, false),
        ("joule_ma2s", m.joule_ma2s, false),
        ("sigma_obs_deg_s", m.sigma_obs_deg_s, false),
        ("sigma_bd_deg_s", m.sigma_bd_deg_s, false),
    ]
}

/// The 12 cells' metrics for each seed, at `dt_ms` on top of `model`'s
/// defaults: `[cell][seed][metric]`.
fn table_over_seeds(model: &str, dt_ms: f64) -> Vec<Vec<Values>> {
    let mut out = Vec::new();
    for (ctrl, _) in CONTROLLERS {
        for phi in PAPER_PHIS_DEG {
            let runs = SEEDS
                .map(|seed| {
                    let base = link::decode(&format!(
                        "v={}&model={model}&plant_dt_ms={dt_ms}&seed={seed}",
                        link::VERSION
                    ))
                    .expect("a valid link");
                    values(&cell(&base, ctrl, phi).metrics)
                })
                .collect();
            out.push(runs);
        }
    }
    out
}

fn mean_and_variance(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
    (mean, var)
}

/// Every metric of `model`'s Table I at `dt_ms` that is outside the
/// tolerance of the table at `dt_ms / 10`, described.
fn outside_the_tolerance(model: &str, dt_ms: f64) -> Vec<String> {
    let coarse = table_over_seeds(model, dt_ms);
    let fine = table_over_seeds(model, dt_ms / 10.0);
    let n = SEEDS.count() as f64;
    let mut outside = Vec::new();
    for (i, (c, f)) in coarse.iter().zip(&fine).enumerate() {
        let (ctrl, phi) = (
            CONTROLLERS[i / PAPER_PHIS_DEG.len()].1,
            PAPER_PHIS_DEG[i % PAPER_PHIS_DEG.len()],
        );
        for k in 0..7 {
            let (name, _, angle) = c[0][k];
            let a: Vec<f64> = c.iter().map(|r| r[k].1).collect();
            let b: Vec<f64> = f.iter().map(|r| r[k].1).collect();
            let ((ma, va), (mb, vb)) = (mean_and_variance(&a), mean_and_variance(&b));
            let diff = (ma - mb).abs();
            let standard_error = (va / n + vb / n).sqrt();
            let tol = if angle {
                ANGLE_TOL_DEG
            } else {
                RELATIVE_TOL * mb.abs()
            };
            if diff.is_nan() || (diff > tol && diff > 3.0 * standard_error) {
                outside.push(format!(
                    "{model} {ctrl} at {phi}°, {name}: {ma:.4} at {dt_ms} ms against \
                     {mb:.4} at {} ms ({:.1} standard errors)",
                    dt_ms / 10.0,
                    diff / standard_error
                ));
            }
        }
    }
    outside
}

/// The largest candidate within the tolerance for `model`, with what put
/// each larger one outside it.
fn largest_within_tolerance(model: &str) -> (Option<f64>, Vec<String>) {
    let mut rejected = Vec::new();
    for dt in CANDIDATES_MS {
        let outside = outside_the_tolerance(model, dt);
        if outside.is_empty() {
            return (Some(dt), rejected);
        }
        rejected.extend(outside);
    }
    (None, rejected)
}

fn default_plant_step_ms() -> f64 {
    match ParamSpec::find("plant_dt_ms").map(|p| p.kind) {
        Some(ParamKind::Number { default, .. }) => default,
        other => panic!("plant_dt_ms is not a number: {other:?}"),
    }
}

#[test]
fn the_default_step_is_the_largest_within_tolerance_of_a_ten_times_finer_one() {
    let default = default_plant_step_ms();
    assert_eq!(Scenario::default().plant_dt_ms, default);
    let mut strictest = f64::INFINITY;
    for model in ["two_mass", "rigid", "double_integrator"] {
        let (chosen, rejected) = largest_within_tolerance(model);
        println!("{model}: {chosen:?} ms; larger steps outside the tolerance:");
        for r in &rejected {
            println!("  {r}");
        }
        let chosen = chosen.unwrap_or_else(|| panic!("{model}: no candidate: {rejected:#?}"));
        strictest = strictest.min(chosen);
        if model == "double_integrator" {
            // No friction, no cable: every candidate is within the
            // tolerance, so this model does not bind.
            assert_eq!(chosen, CANDIDATES_MS[0], "{rejected:#?}");
        } else {
            // The models with friction bind, and the step above the
            // default is outside the tolerance for each: the default is
            // the largest, not merely one within it.
            assert_eq!(chosen, default, "{model}: {rejected:#?}");
            assert!(!rejected.is_empty(), "{model}: every candidate passed");
        }
    }
    assert_eq!(strictest, default);
}
