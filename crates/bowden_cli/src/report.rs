//! The reproduction report, `docs/REPRODUCTION.md`, generated from the
//! simulation so that it can always be regenerated and checked.

use std::fmt::Write;

use bowden_core::figures::{fig11, fig6, FIG6_FREQS_HZ, PAPER_PHIS_DEG};
use bowden_core::table1::{table1, Table1, CONTROLLERS, PAPER, PAPER_SIGMA};
use bowden_core::{gain_check, Metrics, Scenario};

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
            if trend.holds {
                "holds"
            } else {
                "**does not hold**"
            },
            cell(&trend.detail)
        )
        .ok();
    }
    out
}

/// Text for a markdown table cell: pipes escaped.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// Four significant digits; a dash for a missing value.
fn fmt(v: Option<f64>) -> String {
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
    let t = table1(&base);
    let mut out = String::new();
    out.push_str(HEADER);
    out.push_str("\n## Table I\n\n");
    out.push_str(&table1_markdown(&t));
    out.push_str(TREND_NOTES);

    out.push_str("\n## Fig. 11: 1 Hz sine tracking\n\n");
    let (_, cases) = fig11(&base);
    out.push_str(
        "| φ | load | mean \\|error\\| sim (paper) | max delay |\n|---:|---:|---:|---:|\n",
    );
    for c in &cases {
        writeln!(
            out,
            "| {}° | {} kg | **{}°** ({}°) | {} s |",
            c.phi_deg,
            c.load_kg,
            fmt(c.metrics.mae_deg),
            c.paper_mae_deg,
            fmt(c.metrics.max_delay_s)
        )
        .ok();
    }
    out.push_str(FIG11_NOTES);

    out.push_str("\n## Fig. 6: amplitude response θs/θm\n\n| f (Hz) |");
    let fig = fig6(&base);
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

    out.push_str("\n## Gain check at the paper's settings\n\n");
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

const HEADER: &str = "# Reproducing the paper

Generated by `cargo run --release -p bowden_cli -- reproduce > docs/REPRODUCTION.md`;
a test checks that this file matches what that command prints, so do not edit
it by hand. Every number below is a simulation of the default scenario
(`bowden run` with no arguments) with only the keys each section names changed.

## What a model can and cannot show

A model cannot match a real rig's numbers, and this one does not try to fit
them. It aims at the paper's *trends*. The plant's physics is the paper's
where the paper gives it (the capstan law (1), the dynamics (2)–(10), r_m, r_s,
I_m, I_s, μ, F0, the gear, the torque limit, the encoder) and an inference
where it does not (the cable stiffness and damping, the viscous growth with φ,
the stiction, the encoder noise); each inference is named in the parameter
table and below.

## Modelling choices

- **Gain units (`gain_units=deg`, default).** The laws (13), (15) have
  fractional powers, so the paper's gains mean different controllers on
  degrees and on radians. Read as degrees, with the law's output used in (11)
  as it is, the twisting law lands near Table I (rise ≈ 0.1 s at φ = 0°, tens of
  degrees of overshoot); read as radians it is several times slower. A program
  that keeps angles in degrees end to end does exactly this, so it is the
  default; `rad` is the dimensionally consistent alternative. The observer is
  always fed the acceleration that the nominal model (10) predicts for the
  applied torque, in its own units.
- **Observer (`obs=sto_explicit`, default).** With explicit Euler at h = 5 ms
  the observer settles into a 2-cycle whose σ (22) is about 130 deg/s: the size
  of the paper's 130–397 deg/s. The implicit scheme (`sto_implicit`,
  control.md §3) removes it.
- **Friction.** The two-mass plant loses T_C = r_s F0 (e^{μφ} − 1) +
  (1 − e^{−μφ}) |τc| in the sheath, with stiction 1.3 T_C and a viscous
  term (b0 + b1 φ/2π) θ̇ that grows with the bending, the paper's finding.
  The pretension springs generate F0 (Sec. II-B); pretension keeps both cables
  taut until one goes slack and the stiffness halves.
- **Encoder noise (`noise_counts=1`, default).** One count of Gaussian noise
  on the 8192-count encoder. The backward difference multiplies it by 1/h, so
  the PID (and the adaptive law), which differentiate by backward difference,
  draw current all the time, while the twisting law sees the observer's
  smooth estimate. That is the mechanism of the paper's Joule gap.
- **PID** on the torque in SI units: Kp = 140 N·m/rad, Ki = 1, Kd = 4, on the
  backward-difference velocity.
- **Adaptive baseline: a stand-in.** The paper's [9] is not identified. The
  stand-in is a Slotine–Li adaptive law with a Coulomb + viscous regressor,
  eight parameters. The adaptation gains of control.md §2 (γ_I = 1e-3) drove
  Î, a derivative gain, out of the sampled loop's stable range within tens of
  milliseconds in this plant, so the defaults are γ_I = 1e-5, γ_c = 1e-2,
  γ_v = 1e-3, with projection bounds near ten times the plant's values.
- **Table I's φ_ref** is 0°: the controller does not know the bending, which
  is the robustness the paper tests. Steps run 3 s.
";

const TREND_NOTES: &str = "
Where a trend does not hold, the reasons we know of:

- **PID steady-state error.** The paper's PID ends 1.66° off at 360°. A PID
  with Kp = 140 N·m/rad would need 4 N·m to sit 1.66° off, more than the
  motor's 2.5 N·m, so the rig's friction (or its PID's units) must differ
  from what the paper states; in the model, the PID's error stays near the
  encoder's noise and friction level.
- **σ of the backward difference.** The paper's 2,611–11,967 deg/s are 100 to
  1,000 times what an 8192-count encoder read at 200 Hz can produce (one count
  over 5 ms is 8.8 deg/s). Something on the rig (timing jitter, missed
  samples) made the backward difference far noisier than quantisation; the
  model has only encoder noise, so the observer's σ is not 6 % of it.
- **Joule losses** are reported in mA²·s with i = τ / (Kt N). The paper's
  values imply tens of mA rms, while accelerating I_s at the observed rates
  takes amps, so only the ratios between controllers compare.
";

const FIG11_NOTES: &str = "
The amplitude is 30° (Fig. 11 does not state it). The model's feedback
linearisation knows the load exactly (τd in (11)), so the load changes the
error much less than on the rig, where the paper attributes the growth to the
cable stretching under load, which this model's cable does only through its
stiffness.
";

const FIG6_NOTES: &str = "
The motor is in position mode: the main joint follows ±2° sines exactly (a
geared motor's own position loop is stiff and fast next to the cables), and
θs answers through the cables. Amplitudes are half the peak-to-peak of the
last period. The paper reports ±6 % up to 5 Hz and +8 % at 10 Hz at 360°;
the cable stiffness of 600 N·m/rad (a resonance near 34 Hz) was chosen to
approach it.
";

const GAIN_NOTES: &str = "
λ0 is derived from the disturbance bound of Fig. 2 (F0 term, viscous term
neglected), in the observer's units. With the paper's gains, (19) admits
λ0 < k2·k3/k1 = 0.76, so the conditions hold only where the bound is small;
and (14) asks w to vanish with the velocity error, which Coulomb friction does
not. The paper's gains therefore give practical, not exact, finite-time
stability, consistent with its non-zero steady-state errors.
";

const UNITS_NOTES: &str = "
Degrees make the same gains about √57 ≈ 7.6 times stiffer in the velocity
term and 57^(2/3) ≈ 15 times in the position term. The explicit observer's
σ is its 2-cycle, in every unit.
";
