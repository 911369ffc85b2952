//! The reproduction report, `docs/REPRODUCTION.md`, generated from the
//! simulation so that it can always be regenerated and checked.

use std::fmt::Write;

use bowden_core::calibrate::{self, JouleReading, OvershootReading, Readings};
use bowden_core::figures::{fig11, fig6_at_link_substep, FIG6_FREQS_HZ, PAPER_PHIS_DEG};
use bowden_core::params::V1_DEFAULTS;
use bowden_core::table1::{table1, Table1, Trend, CONTROLLERS, PAPER, PAPER_SIGMA};
use bowden_core::{gain_check, ControllerKind, Metrics, Scenario};

/// Table I as markdown: one table per metric, simulated value and the
/// paper's in parentheses, then the trends.
pub fn table1_markdown(t: &Table1) -> String {
    let mut out = String::new();
    type Pick = fn(&Metrics) -> Option<f64>;
    let rows: [(&str, Pick, usize); 5] = [
        ("Steady-state error (deg)", |m| m.sse_deg, 0),
        ("Overshoot (deg)", |m| m.overshoot_deg, 1),
        ("Rise time 10–90 % (s)", |m| m.rise_time_s, 2),
        ("ITAE (deg·s)", |m| Some(m.itae_deg_s), 3),
        ("Joule effect (mA²·s)", |m| Some(m.joule_ma2s), 4),
    ];
    writeln!(out, "Each cell: **simulated** (paper).\n").ok();
    for (title, pick, which) in rows {
        writeln!(
            out,
            "| {title} | φ = 0° | 90° | 180° | 360° |\n|---|---:|---:|---:|---:|"
        )
        .ok();
        for (ci, (_, key)) in CONTROLLERS.iter().enumerate() {
            let paper = PAPER[ci];
            let paper_row = [
                paper.sse_deg,
                paper.overshoot_deg,
                paper.rise_time_s,
                paper.itae_deg_s,
                paper.joule_ma2s,
            ][which];
            write!(out, "| {key} |").ok();
            for (i, p) in paper_row.iter().enumerate() {
                let sim = t.cell(key, i).and_then(|c| pick(&c.metrics));
                write!(out, " **{}** ({p}) |", fmt(sim)).ok();
            }
            out.push('\n');
        }
        out.push('\n');
    }
    writeln!(
        out,
        "| σ (22), twisting runs (deg/s) | φ = 0° | 90° | 180° | 360° |\n|---|---:|---:|---:|---:|"
    )
    .ok();
    for (row, (label, pick)) in [
        (
            "super-twisting observer",
            (|m: &Metrics| m.sigma_obs_deg_s) as fn(&Metrics) -> f64,
        ),
        ("backward difference", |m: &Metrics| m.sigma_bd_deg_s),
    ]
    .into_iter()
    .enumerate()
    {
        write!(out, "| {label} |").ok();
        for (i, p) in PAPER_SIGMA[row].iter().enumerate() {
            let sim = t.cell("twisting", i).map(|c| pick(&c.metrics));
            write!(out, " **{}** ({p}) |", fmt(sim)).ok();
        }
        out.push('\n');
    }
    out
}

/// Table I's cells, then its trends and, for each that does not hold, why.
pub fn table1_report(t: &Table1) -> String {
    let mut out = table1_markdown(t);
    writeln!(
        out,
        "\n### The paper's trends\n\n| trend | in the simulation | numbers |\n|---|---|---|"
    )
    .ok();
    for trend in &t.trends {
        writeln!(
            out,
            "| {} | {} | {} |",
            cell(trend.claim),
            verdict(trend.holds),
            cell(&trend.detail)
        )
        .ok();
    }
    reasons(&mut out, &t.trends);
    out
}

fn verdict(holds: bool) -> &'static str {
    if holds {
        "holds"
    } else {
        "**does not hold**"
    }
}

/// For each trend that does not hold, its reason under an anchor the page
/// links to (`#trend-<key>`).
fn reasons(out: &mut String, trends: &[Trend]) {
    let failing: Vec<&Trend> = trends.iter().filter(|t| !t.holds).collect();
    if failing.is_empty() {
        return;
    }
    out.push_str("\nWhere a trend does not hold:\n\n");
    for t in failing {
        let why = if t.reason.is_empty() {
            "No physical reason is known: the calibrated model simply does not show it."
        } else {
            t.reason.as_str()
        };
        writeln!(
            out,
            "- <a id=\"trend-{}\"></a>**{}** {}\n",
            t.key, t.claim, why
        )
        .ok();
    }
}

/// Text for a markdown table cell: pipes escaped.
pub fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// Four significant digits; a dash for a missing value.
pub fn fmt(v: Option<f64>) -> String {
    match v {
        None => "—".into(),
        Some(v) if !v.is_finite() => "—".into(),
        Some(0.0) => "0".into(),
        Some(v) => {
            let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
            format!("{v:.digits$}")
        }
    }
}

/// The whole report.
pub fn reproduction() -> String {
    let base = Scenario::default();
    let readings = Readings::default();
    let t = table1(&base);
    let mut out = String::new();
    out.push_str(HEADER);

    out.push_str("\n## The calibration\n\n");
    out.push_str(CALIBRATION_NOTES);
    calibration_section(&mut out, &base, readings);

    out.push_str("\n## Table I\n\n");
    out.push_str(&table1_markdown(&t));
    let mut implicit = base.clone();
    implicit.set("obs", "sto_implicit").ok();
    let ti = table1(&implicit);
    out.push_str("\n### The paper's trends, under both observer discretisations\n\n");
    out.push_str("| trend | sto_explicit (default) | sto_implicit | numbers (sto_explicit) |\n|---|---|---|---|\n");
    for (a, b) in t.trends.iter().zip(&ti.trends) {
        // Every trend has one `#trend-<key>` that the page's ✗ links to: a
        // trend that does not hold here has it on its reason below, one
        // that holds (and may not at other settings) on its row.
        let anchor = if a.holds {
            format!("<a id=\"trend-{}\"></a>", a.key)
        } else {
            String::new()
        };
        writeln!(
            out,
            "| {anchor}{} | {} | {} | {} |",
            cell(a.claim),
            verdict(a.holds),
            verdict(b.holds),
            cell(&a.detail)
        )
        .ok();
    }
    writeln!(
        out,
        "\n{} of {} trends hold under the default explicit observer, {} under the implicit one.",
        t.trends.iter().filter(|t| t.holds).count(),
        t.trends.len(),
        ti.trends.iter().filter(|t| t.holds).count()
    )
    .ok();
    seeds_section(&mut out, &base, &t);
    reasons(&mut out, &t.trends);
    out.push_str(IMPLICIT_NOTES);
    for tr in ti
        .trends
        .iter()
        .filter(|t| ["tw_sse", "sigma"].contains(&t.key))
    {
        writeln!(out, "- sto_implicit, {}: {}", tr.key, tr.detail).ok();
    }

    out.push_str("\n## Which readings the numbers support\n\n");
    out.push_str(READINGS_NOTES);
    readings_section(&mut out, &base);

    out.push_str("\n## Encoder noise and sample-time jitter\n\n");
    out.push_str(NOISE_NOTES);
    noise_section(&mut out, &base, readings);

    out.push_str("\n## The adaptive stand-in on the calibrated plant\n\n");
    out.push_str(ADAPTIVE_NOTES);
    adaptive_section(&mut out, &base);

    out.push_str("\n## Fig. 11: 1 Hz sine tracking\n\n");
    let (_, cases) = fig11(&base);
    let mut known = base.clone();
    known.set("load_comp", "known").ok();
    let (_, cases_known) = fig11(&known);
    out.push_str(
        "| φ | load | mean \\|error\\| sim (paper) | max delay | with `load_comp=known` |\n|---:|---:|---:|---:|---:|\n",
    );
    for (c, u) in cases.iter().zip(&cases_known) {
        writeln!(
            out,
            "| {}° | {} kg | **{}°** ({}°) | {} s | {}° |",
            c.phi_deg,
            c.load_kg,
            fmt(c.metrics.mae_deg),
            c.paper_mae_deg,
            fmt(c.metrics.max_delay_s),
            fmt(u.metrics.mae_deg)
        )
        .ok();
    }
    out.push_str(FIG11_NOTES);

    out.push_str("\n## Fig. 6: amplitude response θs/θm\n\n| f (Hz) |");
    // At the link's own sub-step throughout, as the calibration computes it.
    let fig = fig6_at_link_substep(&base);
    for phi in PAPER_PHIS_DEG {
        write!(out, " φ = {phi}° |").ok();
    }
    out.push_str("\n|---:|---:|---:|---:|---:|\n");
    for (i, f) in FIG6_FREQS_HZ.iter().enumerate() {
        write!(out, "| {f} |").ok();
        for phi in PAPER_PHIS_DEG {
            let v = fig
                .column(&format!("ratio_phi_{phi}_pct"))
                .and_then(|c| c.get(i).copied());
            write!(out, " {} % |", fmt(v)).ok();
        }
        out.push('\n');
    }
    out.push_str(FIG6_NOTES);

    out.push_str("\n## Gain check at the calibrated settings\n\n");
    for (units, phi) in [("deg", 0.0), ("deg", 360.0), ("rad", 0.0), ("rad", 360.0)] {
        let mut s = base.clone();
        s.set("gain_units", units).ok();
        s.phi_deg = phi;
        let g = gain_check::check(&s);
        writeln!(
            out,
            "- `gain_units={units}`, φ = {phi}°: λ0 = {} (derived):",
            fmt(Some(g.lambda0))
        )
        .ok();
        for c in &g.conditions {
            writeln!(
                out,
                "  {} {} {}: {}",
                if c.holds { "✓" } else { "✗" },
                c.equation,
                c.inequality,
                c.detail
            )
            .ok();
        }
    }
    out.push_str(GAIN_NOTES);

    out.push_str("\n## Gain units and discretisation, side by side\n\n");
    out.push_str("The 60° step at φ = 0° with the paper's gains, twisting controller:\n\n");
    out.push_str("| gain_units | observer | overshoot | rise time | sse | σ observer |\n|---|---|---:|---:|---:|---:|\n");
    for units in ["deg", "rad"] {
        for obs in ["sto_explicit", "sto_implicit", "diff"] {
            let mut s = base.clone();
            s.set("gain_units", units).ok();
            s.set("obs", obs).ok();
            let m = Metrics::of(&bowden_core::run(&s), &s);
            writeln!(
                out,
                "| {units} | {obs} | {}° | {} s | {}° | {} deg/s |",
                fmt(m.overshoot_deg),
                fmt(m.rise_time_s),
                fmt(m.sse_deg),
                fmt(Some(m.sigma_obs_deg_s))
            )
            .ok();
        }
    }
    out.push_str(UNITS_NOTES);
    out
}

/// The fitted set beside the version-1 values, the costs, and every
/// observation at the defaults by role.
fn calibration_section(out: &mut String, base: &Scenario, readings: Readings) {
    let v1 = Scenario::defaults_of("1");
    let cost = |s: &Scenario| calibrate::training_cost(s, readings);
    writeln!(
        out,
        "The training cost ½Σr² is **{}** at these defaults, against {} at the version-1 defaults (the model before calibration).\n",
        fmt(Some(cost(base))),
        fmt(Some(cost(&v1)))
    )
    .ok();
    out.push_str("| parameter | version 1 | calibrated | fitted within |\n|---|---:|---:|---|\n");
    let fitted = calibrate::default_fit();
    for (key, old) in V1_DEFAULTS {
        let now = base.value_text(key).unwrap_or_default();
        let bounds = fitted
            .iter()
            .find(|b| b.key == *key)
            .map(|b| format!("{}–{}", b.lo, b.hi))
            .unwrap_or_else(|| "a reading, not fitted (below)".into());
        writeln!(out, "| `{key}` | {old} | {now} | {bounds} |").ok();
    }
    out.push_str("\nEach bound's physical justification is in its parameter's description (`docs/LINKS.md`, the page's tooltips).\n");
    let obs = calibrate::observations(base, readings);
    for (role, title) in crate::calibrate::TITLES {
        crate::calibrate::observation_table(out, &obs, role, title);
    }
}

/// Each trend at seeds 1–8: the encoder noise and the jitter drawn again.
fn seeds_section(out: &mut String, base: &Scenario, t: &Table1) {
    const SEEDS: [u32; 8] = [1, 2, 3, 4, 5, 6, 7, 8];
    let runs: Vec<Table1> = SEEDS
        .iter()
        .map(|&seed| {
            let mut s = base.clone();
            s.seed = f64::from(seed);
            table1(&s)
        })
        .collect();
    writeln!(
        out,
        "\nA joint sticks where the noise and the jitter leave it, so each trend is also checked with them drawn again, at seeds 1–8 (the default is seed {}):\n",
        base.seed
    )
    .ok();
    out.push_str("| trend | holds at seeds 1–8 |\n|---|---|\n");
    for (i, tr) in t.trends.iter().enumerate() {
        let marks: Vec<&str> = runs
            .iter()
            .map(|r| if r.trends[i].holds { "✓" } else { "✗" })
            .collect();
        let n = runs.iter().filter(|r| r.trends[i].holds).count();
        writeln!(
            out,
            "| `{}` | {} ({n} of {}) |",
            tr.key,
            marks.join(" "),
            SEEDS.len()
        )
        .ok();
    }
    let counts: Vec<String> = runs
        .iter()
        .map(|r| r.trends.iter().filter(|t| t.holds).count().to_string())
        .collect();
    writeln!(
        out,
        "\nTrends that hold at seeds 1–8: {}.",
        counts.join(", ")
    )
    .ok();
}

/// The training cost at the calibrated plant under each alternative reading.
fn readings_section(out: &mut String, base: &Scenario) {
    let cost = calibrate::training_cost;
    let chosen = Readings::default();
    out.push_str("| reading | training cost |\n|---|---:|\n");
    writeln!(out, "| the defaults: overshoot in % of the step, Joule in A²·ms, `pid_units=lk`, `obs_input=law`, `obs=sto_explicit`, `phi_ref_src=true`, `gain_units=deg` | **{}** |", fmt(Some(cost(base, chosen)))).ok();
    let mut r = chosen;
    r.overshoot = OvershootReading::Degrees;
    writeln!(
        out,
        "| overshoot in degrees, as labelled | {} |",
        fmt(Some(cost(base, r)))
    )
    .ok();
    let mut r = chosen;
    r.joule = JouleReading::MilliampSquaredSeconds;
    writeln!(
        out,
        "| Joule in mA²·s, as labelled | {} |",
        fmt(Some(cost(base, r)))
    )
    .ok();
    for (key, value, what) in [
        ("pid_units", "si", "PID gains in N·m per rad"),
        (
            "obs_input",
            "model",
            "the observer fed the nominal model's acceleration",
        ),
        ("obs", "sto_implicit", "the observer by implicit Euler"),
        (
            "phi_ref_src",
            "given",
            "the linearisation at φ_ref = 0° whatever the bend",
        ),
        ("gain_units", "rad", "the laws on radians"),
    ] {
        let mut s = base.clone();
        s.set(key, value).ok();
        writeln!(
            out,
            "| {what} (`{key}={value}`) | {} |",
            fmt(Some(cost(&s, chosen)))
        )
        .ok();
    }
}

/// How the trends move with the encoder noise and the jitter.
fn noise_section(out: &mut String, base: &Scenario, readings: Readings) {
    out.push_str("| noise (counts) | jitter (ms) | training cost | trends that hold | twisting/PID Joule at 0° | PID ITAE 360°/0° | σ obs/σ BD at 0° |\n|---:|---:|---:|---:|---:|---:|---:|\n");
    for noise in [0.0, base.noise_counts, 0.5, 1.0, 1.5] {
        for jitter in [0.0, base.jitter_ms] {
            let mut s = base.clone();
            s.noise_counts = noise;
            s.jitter_ms = jitter;
            let t = table1(&s);
            let cost = calibrate::training_cost(&s, readings);
            let m = |ctrl, i| t.cell(ctrl, i).map(|c| c.metrics);
            let ratio = |a: Option<f64>, b: Option<f64>| a.zip(b).map(|(a, b)| a / b);
            writeln!(
                out,
                "| {noise} | {jitter} | {} | {} of {} | {} | {} | {} |",
                fmt(Some(cost)),
                t.trends.iter().filter(|t| t.holds).count(),
                t.trends.len(),
                fmt(ratio(
                    m("twisting", 0).map(|m| m.joule_ma2s),
                    m("pid", 0).map(|m| m.joule_ma2s)
                )),
                fmt(ratio(
                    m("pid", 3).map(|m| m.itae_deg_s),
                    m("pid", 0).map(|m| m.itae_deg_s)
                )),
                fmt(ratio(
                    m("twisting", 0).map(|m| m.sigma_obs_deg_s),
                    m("twisting", 0).map(|m| m.sigma_bd_deg_s)
                )),
            )
            .ok();
        }
    }
}

/// Whether the adaptive stand-in settles: its torque and motion after the
/// first second of a 6 s step, at the old and the new λ.
fn adaptive_section(out: &mut String, base: &Scenario) {
    out.push_str("| λ | φ | τ rms after 1 s (N·m) | saturated samples after 1 s | θs peak to peak after 1 s (deg) |\n|---:|---:|---:|---:|---:|\n");
    for lambda in [65.0, base.ad_lambda] {
        for phi in PAPER_PHIS_DEG {
            let mut s = bowden_core::table1::scenario(base, ControllerKind::Adaptive, phi);
            s.ad_lambda = lambda;
            s.dur_s = 6.0;
            let traj = bowden_core::run(&s);
            let late: Vec<usize> = (0..traj.len()).filter(|&i| traj.t_s[i] >= 1.0).collect();
            let rms = (late
                .iter()
                .map(|&i| traj.tau_nm[i] * traj.tau_nm[i])
                .sum::<f64>()
                / late.len().max(1) as f64)
                .sqrt();
            let saturated = late
                .iter()
                .filter(|&&i| traj.tau_nm[i].abs() >= s.tau_max_nm)
                .count();
            let (lo, hi) = late
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                    (lo.min(traj.theta_s_rad[i]), hi.max(traj.theta_s_rad[i]))
                });
            writeln!(
                out,
                "| {lambda} | {phi}° | {} | {saturated} | {} |",
                fmt(Some(rms)),
                fmt(Some((hi - lo).to_degrees()))
            )
            .ok();
        }
    }
}

const HEADER: &str = "# Reproducing the paper

Generated by `cargo run --release -p bowden_cli -- reproduce > docs/REPRODUCTION.md`;
a test checks that this file matches what that command prints, so do not edit
it by hand. Every number below is a simulation of the default scenario
(`bowden run` with no arguments) with only the keys each section names changed.

## What a model can and cannot show

The plant's physics is the paper's where the paper gives it (the capstan law
(1), the dynamics (2)–(10), r_m, r_s, I_m, I_s, μ, the gear, the torque limit,
the encoder, the gains) and is **calibrated** to the paper's own measurements
where it does not: the friction beyond the capstan law, the cable, the motor's
rotor, the encoder noise and the sample-time jitter. One parameter set serves
every bend. A model fitted to one rig's table cannot match every number, and
some of the paper's numbers cannot come from any plant with the paper's stated
parameters; each such cell, and each trend the model misses, carries its
argument below.

## Modelling choices

- **Friction.** The two-mass plant loses, when sliding,
  T_C = c0 + r_s F0 (e^{μφ} − 1) + (1 − e^{−μφ}) max(share · 2 T_pre r_s, |τc|):
  a bend-independent Coulomb term (bearings), the paper's F0 term (6), and the
  capstan share of the larger of the pretension that rubs (two antagonistic
  cables rub with the sum of their tensions) and the transmitted torque.
  Stiction is a multiple of T_C, with a Stribeck fall, and a viscous term
  (b0 + b1 φ/2π) θ̇ grows with the bend.
- **The motor's rotor** (N² J_rotor) is on the plant's main joint; the
  controller's model (8) keeps the paper's I_m.
- **Sample-time jitter.** Each sample is taken δ after its nominal time (σ
  calibrated, 0.63 ms, within what a Raspberry Pi under Linux shows), and
  the laws and the backward difference still divide by h.
- **Gain units (`gain_units=deg`).** The laws (13), (15) have fractional
  powers; read as degrees, with the law's output used in (11) as it is, the
  paper's gains land near Table I, as a program that keeps angles in degrees
  end to end would. `rad` is the dimensionally consistent alternative.
- **The observer** is explicit Euler (`obs=sto_explicit`), fed the law's own
  number v, research/control.md's reading of (15) (`obs_input=law`); its
  2-cycle gives σ ≈ 126 deg/s, at the low end of the paper's 130–400 deg/s.
- **The load is not known to the linearisation (`load_comp=none`).** (11)
  compensates the cables and the friction it models; an arm's gravity torque
  is a disturbance the law rejects, as the paper's \"robustness against
  external loading\" (Fig. 11) reads.
- **The PID's gains are LK iqControl counts per degree (`pid_units=lk`)**, as
  a program that sends its output straight as the 0xA1 torque command would:
  under that reading the paper's PID errors are possible at all (below).
- **φ_ref follows the bend (`phi_ref_src=true`)** in Table I: the paper names
  a φ_ref only for Fig. 11 (90° at both bends), so its Table I runs read as
  linearised at the bend they ran at. Fig. 11 keeps φ_ref = 90°.
- **The adaptive baseline is a stand-in** (the paper's [9] is not
  identified): a Slotine–Li law with a Coulomb + viscous regressor, eight
  parameters, λ = 55 (below).
- Steps run 3 s.
";

const CALIBRATION_NOTES: &str =
    "The defaults (link version 3) are what `bowden calibrate --trend-rows --link
'v=1&phi_ref_src=true&pid_units=lk&ad_lambda=55&obs_input=law&load_comp=none'`
prints: the version-1 model, with the readings chosen below, fitted by bounded
Levenberg–Marquardt (`levenberg-marquardt` on `nalgebra`) after a Halton search
of the bounds; a test checks that it prints exactly `v=3`. The objective is
½Σr² over the training rows, each residual the gap to the paper over a
tolerance of its kind: 0.1° + 25 % on |sse|, 3° on overshoot, 10 % on rise
time, 30 % on the ITAE at 0° and 20 % on its growth from 0° at 90–360° (how a
controller degrades with the bend is the paper's point), 30 % on Joule, 50 % on
σ, and 1 % point outside Fig. 6's stated bands. With `--trend-rows` the
paper's stated comparisons between trained cells are rows too (twisting within
0.24°, PID's growth, twisting below PID by 54 % at 180° and 360°, twisting's
ITAE highest at 0°, the falling overshoot, the rise times), each zero while it
holds and otherwise its distance past the paper's threshold over 10 % (0.1°
for |sse|, 3° for overshoot). The fitted values are rounded to four
significant digits, and everything below is at the rounded values. The v=2
defaults were the same fit without the trend rows, with the observer fed the
nominal model and the load known to (11): cost 130.4 on its own rows and 11
of 17 trends at seed 1, 8–11 over seeds 1–8 (`docs/LINKS.md` keeps them for
`v=2` links).
";

const IMPLICIT_NOTES: &str = "
Under `sto_implicit` the observer no longer chatters, and the twisting law
stalls against the friction: the explicit scheme's 2-cycle is a dither that
carries it through the stiction, and with the dither gone the phantom velocity
the observer reads while the joint sticks (it is told the torque accelerates
the joint) takes the push away:
";

const READINGS_NOTES: &str =
    "The table gives the training cost at the calibrated plant with one reading
changed at a time and nothing refitted. The overshoot row fits much better as
a percentage of the 60° step than as degrees (the adaptive law's 47.75 would
be an 80 % overshoot), and the Joule row as Σi²·Δt with Δt counted in ms.

Refitted from the version-1 model under each alternative instead, without
the trend rows (`bowden calibrate --link
'v=1&phi_ref_src=true&pid_units=lk&ad_lambda=55&KEY=VALUE'`, about 20 s each,
run when the v=2 defaults were fitted), the cost at the rounded fit and the
trends that then held were:

| reading | refitted cost | trends that hold |
|---|---:|---:|
| the v=2 defaults | 130.4 | 11 of 17 |
| `phi_ref_src=given` | 158.9 | 13 of 17 |
| `pid_units=si` | 176.9 | 11 of 17 |
| `obs_input=law` | 196.1 | 12 of 17 |
| `obs=sto_implicit` | 486.5 | 6 of 17 |

The v=2 defaults were the lowest cost; with the linearisation at φ_ref = 0°
the fit ends in a less frictional plant, where two more trends hold and the
twisting law is slower. The implicit observer's σ is a hundredth of the
paper's, which rules it out as what the paper ran.

**Fitting the trends too: the v=3 defaults.** With the paper's stated
comparisons as rows of the objective, the observer fed the law's number and
the load left to the law as a disturbance (the command above, 11 s), the fit
reaches cost 185.6 (its cells alone fit worse than v=2's, which is the price
of the trends) and 13 of 17 trends, every one but the four argued below:
twisting's ITAE 71 % and 77 % below PID's at 180° and 360°, and Fig. 11 1.60°
with no load, 1.90° with 0.25 kg. It holds 12 or 13 at each of seeds 1–8
(the table of seeds below). With trend rows, the other readings fit as
(cost, trends at seed 1): `phi_ref_src=given` 141.8 and 14, but 9–12 over
seeds 2–8; `obs_input=model` 147.1 and 11; `pid_units=si` 291.0 and 10;
`obs=sto_implicit` 931.6 and 9. The law's number as the observer's input
needs the angle read within its period: with the angle one period old (the
rig's `angle_read=reply`, the motor's reply to the command before) the
default step oscillates and ends 7° short on the virtual rig, where the
model's input ends within 0.1°. The simulation reads the encoder at the
sample itself unless told otherwise: with `meas_delay=1` it sees what such a
rig sees (a rig test checks that it then follows the rig's recording of that
run, and without it does not). Fitted with that delay (`bowden calibrate
--link 'v=1&phi_ref_src=true&pid_units=lk&ad_lambda=55&meas_delay=1'`), the
paper's numbers fit much worse: cost 339.0 and 11 of 17 trends, 348.3 and 8
with the trend rows. The paper's numbers are those of a loop that reads the
angle within its period (an inference from this fit, not something the paper
states), and the rig reads it so by default (`angle_read=fresh`): each period
reads state 2 (0x9C) and commands on its reply. The defaults' step, driven
by `bowden drive` over the virtual rig's pty, then ends at 60.06°, and at
52.96° on replies (a rig test pins both).

";
const NOISE_NOTES: &str = "The AMT102 is a capacitive quadrature encoder: it reads whole counts and
flickers by a count at most, so the fit keeps `noise_counts` within 0–1.5.
How the trends move with it and with the jitter, everything else at the
defaults:

";

const ADAPTIVE_NOTES: &str =
    "λ = 55 was chosen on the v=2 plant, where control.md's λ = 65 hunted at 0°
with saturated samples after the first second and 55 was the largest of 65,
55, 50, … at which the stand-in settled at every bend. On the v=3 plant
neither saturates after the first second at any bend (the table); at λ = 55
the stand-in keeps a small hunt at 0°, and it ends degrees off at 90–360°
(Table I), where the calibrated friction holds it. Its other seven parameters
are as before. It is a held-out model: none of its numbers was fitted, and
λ stays 55 so that it is the same law the v=2 fit saw.

";

const FIG11_NOTES: &str = "
Held out. The amplitude is 30° (Fig. 11 does not state it); φ_ref is 90° at
both bends, λ1 = 6 and k1 = 600, as the paper gives. The feedback
linearisation does not know the load (`load_comp=none`): its gravity torque
is a disturbance the law rejects, and the error grows with the mass, as on
the paper's rig (which attributes the growth to the cable stretching under
load). The last column is the other reading (`load_comp=known`, the v=2
default): (11) compensates the load exactly, and the error hardly moves with
the mass.
";

const FIG6_NOTES: &str = "
The motor is in position mode: the main joint follows ±2° sines exactly (a
geared motor's own position loop is stiff and fast next to the cables), and
θs answers through the cables. Amplitudes are half the peak-to-peak of the
last period. The paper reports ±6 % up to 5 Hz, +8 % at 10 Hz at 360°, and
±3.5 % below 2 Hz; the calibration fits the cable's stiffness and damping to
those.
";

const GAIN_NOTES: &str = "
λ0 is derived from the disturbance bound of Fig. 2 with the calibrated plant's
whole friction at rest (the F0 term, the pretension that rubs and the bearings;
viscous term neglected), in the observer's units. With the paper's gains, (19)
admits λ0 < k2·k3/k1 = 0.76, and (14) asks w to vanish with the velocity
error, which Coulomb friction does not: the paper's gains give practical, not
exact, finite-time stability, consistent with its non-zero steady-state errors.
";

const UNITS_NOTES: &str = "
Degrees make the same gains about √57 ≈ 7.6 times stiffer in the velocity
term and 57^(2/3) ≈ 15 times in the position term. The explicit observer's
σ is its 2-cycle, in every unit.
";
