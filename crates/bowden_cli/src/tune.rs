//! `bowden tune`: the flags read into the core's options, the tune run
//! step by step with its progress on stderr, and the Markdown report.

use bowden_core::tune::{self as core_tune, TuneError, TuneResult, TuneText};
use bowden_core::Scenario;

/// The tune of `base`, or a message and the exit code: 2 for bad input, 1
/// when no candidate beat the base.
pub fn run(base: &Scenario, args: &TuneText<'_>) -> Result<TuneResult, (String, u8)> {
    let fail = |e: TuneError| {
        let code = if e.is_bad_input() { 2 } else { 1 };
        (e.to_string(), code)
    };
    let options = args.options().map_err(fail)?;
    core_tune::tune(base, options, |_| {}).map_err(fail)
}

/// The line that says where the tuned gains are worse than the link's on
/// the held-out seeds, if they are anywhere.
pub fn held_out_failure(r: &TuneResult) -> Option<String> {
    let worse: Vec<String> = r
        .per_point
        .iter()
        .filter(|p| !p.never_worse)
        .map(|p| {
            format!(
                "φ = {}°, μ = {}{} (score {:.3})",
                p.phi_deg,
                p.mu,
                if p.held_out_bend {
                    ", a held-out bend"
                } else {
                    ""
                },
                p.score
            )
        })
        .collect();
    (!worse.is_empty()).then(|| {
        format!(
            "the tuned gains are worse than the link's on the held-out seeds at {}; allowed: another --seed, more --generations or a narrower range",
            worse.join(", ")
        )
    })
}

/// The report: the tuned values, then each grid point and held-out bend
/// before and after.
pub fn markdown(r: &TuneResult) -> String {
    let mut out = String::from("| parameter | tuned |\n|---|---:|\n");
    for (k, v) in &r.params {
        out.push_str(&format!("| `{k}` | {v} |\n"));
    }
    out.push_str(&format!(
        "\nGain units: {}. λ0 = {:.4} for (14) and {:.4} for (19), the largest disturbance bound over the range, at {}; the gain check {}.\n\n",
        if r.units == bowden_core::GainUnits::Radians { "rad" } else { "deg" },
        r.lambda0_ctrl,
        r.lambda0_obs,
        r.worst_point,
        if r.gain_check_ok { "holds at every point" } else { "fails" }
    ));
    out.push_str("On the held-out seeds (means), before → after, at the grid points and then at the held-out bends between them; the training scores are the worst and the mean of the training seeds:\n\n| φ (deg) | μ | ITAE (deg·s) | Joule (mA²·s) | overshoot (deg) | rise (s) | training (worst, mean) | held out | no worse |\n|---:|---:|---|---|---|---|---|---:|---|\n");
    let opt = |v: Option<f64>, d: usize| v.map_or_else(|| "—".to_string(), |v| format!("{v:.d$}"));
    for p in &r.per_point {
        out.push_str(&format!(
            "| {} | {} | {:.3} → {:.3} | {:.0} → {:.0} | {} → {} | {} → {} | {} | {:.3} | {} |\n",
            p.phi_deg,
            p.mu,
            p.before.itae_deg_s,
            p.after.itae_deg_s,
            p.before.joule_ma2s,
            p.after.joule_ma2s,
            opt(p.before.overshoot_deg, 2),
            opt(p.after.overshoot_deg, 2),
            opt(p.before.rise_time_s, 3),
            opt(p.after.rise_time_s, 3),
            match (p.train_score, p.train_mean) {
                (Some(w), Some(m)) => format!("{w:.3}, {m:.3}"),
                _ => "held-out bend".to_string(),
            },
            p.score,
            if p.never_worse { "yes" } else { "no" }
        ));
    }
    out.push_str(&format!(
        "\nObjective: {} over the grid points ({}); score {:.3} on the training seeds {:?} by their worst (what the search minimised), {:.3} by their mean; {:.3} on the held-out seeds {:?} (means){} (the link's own gains score 1). {} candidates run, {} rejected unrun by the gain check, {} runs.\n\nOpen: `bowden run --link '{}'`\n",
        r.options.objective.name(),
        r.options.over.name(),
        r.train_score,
        r.train_seeds,
        r.train_mean_score,
        r.held_out_score,
        r.held_out_seeds,
        r.held_out_bends_score
            .map_or_else(String::new, |v| format!(", {v:.3} at the held-out bends")),
        r.candidates,
        r.rejected,
        r.runs,
        r.link
    ));
    out
}
