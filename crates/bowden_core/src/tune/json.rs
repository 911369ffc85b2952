//! The tune as JSON, as `bowden tune --format json` prints it.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::metrics::Metrics;

use super::tuner::{units_name, TuneResult};

/// The tune as JSON: `link`, `params`, `gain_units`, `per_phi` (each grid
/// point's and then each held-out bend's φ, μ, `before` and `after`
/// metrics on the held-out seeds, the training scores and the held-out
/// score), `gain_check_ok`, and what the tune was. What `bowden tune
/// --format json` prints and the page shows; a non-finite number is null.
#[cfg(feature = "serde")]
pub fn to_json(r: &TuneResult) -> serde_json::Value {
    use crate::calibrate::finite_json as finite;
    let params: serde_json::Map<String, serde_json::Value> = r
        .params
        .iter()
        .map(|(k, v)| (String::from(*k), finite(*v)))
        .collect();
    let metrics = |m: &Metrics| serde_json::to_value(m).unwrap_or(serde_json::Value::Null);
    let per_phi: Vec<serde_json::Value> = r
        .per_point
        .iter()
        .map(|p| {
            serde_json::json!({
                "phi_deg": p.phi_deg,
                "mu": p.mu,
                "held_out_bend": p.held_out_bend,
                "before": metrics(&p.before),
                "after": metrics(&p.after),
                "train_score": p.train_score.map(finite),
                "train_mean": p.train_mean.map(finite),
                "score": finite(p.score),
                "never_worse": p.never_worse,
            })
        })
        .collect();
    let failures: Vec<String> = r
        .gain_check
        .conditions
        .iter()
        .filter(|c| !c.holds)
        .map(|c| format!("{} {}: {}", c.equation, c.inequality, c.detail))
        .collect();
    serde_json::json!({
        "link": r.link,
        "params": params,
        "gain_units": units_name(r.units),
        "per_phi": per_phi,
        "gain_check_ok": r.gain_check_ok,
        "gain_check_failures": failures,
        "never_worse": r.never_worse(),
        "lambda0": {
            "ctrl": finite(r.lambda0_ctrl),
            "obs": finite(r.lambda0_obs),
            "phi_deg": r.worst_point.phi_deg,
            "mu": r.worst_point.mu,
        },
        "objective": r.options.objective.name(),
        "over": r.options.over.name(),
        "seed": r.options.seed,
        "train_seeds": r.train_seeds,
        "held_out_seeds": r.held_out_seeds,
        "train_score": finite(r.train_score),
        "train_mean_score": finite(r.train_mean_score),
        "held_out_score": finite(r.held_out_score),
        "held_out_bends_score": r.held_out_bends_score.map(finite),
        "generations": r.options.generations,
        "offspring": r.options.offspring,
        "candidates": r.candidates,
        "rejected": r.rejected,
        "runs": r.runs,
    })
}
