//! `bowden calibrate`: fit the plant's unknown parameters to the paper's
//! numbers and print the fitted set beside every residual.

use std::fmt::Write;

use bowden_core::calibrate::{
    calibrate, default_fit, Calibration, CalibrationOptions, Observation, Role,
};
use bowden_core::identify::Bounded;
use bowden_core::{link, ParamKind, ParamSpec, Scenario};

use crate::report::{cell, fmt};

/// The options of `bowden calibrate` that shape the fit.
#[derive(clap::Args)]
pub struct FitArgs {
    /// The parameters to fit, comma-separated (default: the eleven the paper
    /// does not give; `bowden calibrate` lists them).
    #[arg(long, value_name = "KEY,KEY,…", value_delimiter = ',')]
    fit: Option<Vec<String>>,
    /// The bounds of a fitted parameter, `key=LO:HI` (repeatable).
    #[arg(long = "bound", value_name = "KEY=LO:HI")]
    bounds: Vec<String>,
    /// Halton points at which the cost is evaluated before the descents.
    #[arg(long, default_value_t = CalibrationOptions::default().samples)]
    samples: usize,
    /// How many of the best points Levenberg–Marquardt descends from.
    #[arg(long, default_value_t = CalibrationOptions::default().descents)]
    descents: usize,
    /// Also fit the comparisons the paper states in words between trained
    /// cells (twisting within 0.24°, PID's growth, twisting below PID, the
    /// falling overshoot, the rise times), each a row that is zero while it
    /// holds. On for the defaults' fit (docs/REPRODUCTION.md).
    #[arg(long)]
    trend_rows: bool,
}

impl FitArgs {
    /// The calibration options, or one line naming what is wrong.
    pub fn options(&self) -> Result<CalibrationOptions, String> {
        let defaults = default_fit();
        let mut fit: Vec<Bounded> = match &self.fit {
            None => defaults.clone(),
            Some(keys) => keys
                .iter()
                .map(|key| bounds_of(key, &defaults))
                .collect::<Result<_, _>>()?,
        };
        for text in &self.bounds {
            let Some((key, range)) = text.split_once('=') else {
                return Err(format!("--bound `{text}`: expected KEY=LO:HI"));
            };
            let Some((lo, hi)) = range.split_once(':') else {
                return Err(format!("--bound `{text}`: expected KEY=LO:HI"));
            };
            let number = |s: &str| {
                s.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        format!(
                            "--bound `{text}`: `{s}` is not a finite number; expected KEY=LO:HI"
                        )
                    })
            };
            let (lo, hi) = (number(lo)?, number(hi)?);
            let Some(b) = fit.iter_mut().find(|b| b.key == key) else {
                return Err(format!(
                    "--bound `{text}`: `{key}` is not fitted; allowed: one of {}",
                    keys(&fit)
                ));
            };
            b.lo = lo;
            b.hi = hi;
        }
        bowden_core::calibrate::check_fit(&fit).map_err(|e| e.to_string())?;
        let mut options = CalibrationOptions {
            fit,
            samples: self.samples,
            descents: self.descents,
            ..CalibrationOptions::default()
        };
        options.readings.trend_rows = self.trend_rows;
        Ok(options)
    }
}

fn keys(fit: &[Bounded]) -> String {
    fit.iter()
        .map(|b| b.key.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The bounds of `key` (`bowden_core::calibrate::bounds_of`), or one line
/// naming what is wrong with it.
fn bounds_of(key: &str, defaults: &[Bounded]) -> Result<Bounded, String> {
    if let Some(b) = bowden_core::calibrate::bounds_of(key) {
        return Ok(b);
    }
    match ParamSpec::find(key).map(|p| p.kind) {
        Some(ParamKind::Choice { .. }) => Err(format!(
            "--fit: `{key}` is a choice, not a number; allowed: numeric keys such as {}",
            keys(defaults)
        )),
        _ => Err(format!(
            "--fit: unknown key `{key}`; allowed: numeric keys such as {}",
            keys(defaults)
        )),
    }
}

/// Runs the calibration on top of `base`.
pub fn run(base: &Scenario, options: &CalibrationOptions) -> Result<Calibration, String> {
    calibrate(base, options).map_err(|e| e.to_string())
}

/// The calibration as JSON (the core's, which the page prints too).
pub fn json(c: &Calibration) -> serde_json::Value {
    bowden_core::calibrate::to_json(c)
}

/// The three roles of an observation, with their titles.
pub const TITLES: [(Role, &str); 3] = [
    (Role::Training, "Training: fitted"),
    (Role::HeldOut, "Held out: predicted, never fitted"),
    (
        Role::Infeasible,
        "Infeasible: the paper's own parameters rule these out",
    ),
];

/// The calibration as markdown: the fitted set, then the residuals by role.
pub fn markdown(c: &Calibration) -> String {
    let mut out = String::new();
    writeln!(
        out,
        "Fitted to the training rows below: cost ½Σr² = {} at the values rounded to {} digits ({} before rounding, {} at the best start), {} runs of the objective after the search, digest `{}`.\n",
        fmt(Some(c.cost)),
        bowden_core::calibrate::SIGNIFICANT_DIGITS,
        fmt(Some(c.fit.cost)),
        fmt(Some(c.fit.start_cost)),
        c.fit.evaluations,
        c.digest_hex()
    )
    .ok();
    out.push_str("| parameter | fitted | bounds |\n|---|---:|---|\n");
    let defaults = default_fit();
    for ((key, value), at_bound) in c.params.iter().zip(&c.fit.at_bound) {
        let bounds = defaults
            .iter()
            .find(|b| &b.key == key)
            .map(|b| format!("{}–{}", b.lo, b.hi))
            .unwrap_or_default();
        let flag = if *at_bound { " (at a bound)" } else { "" };
        writeln!(out, "| `{key}` | {}{flag} | {bounds} |", fmt(Some(*value))).ok();
    }
    writeln!(
        out,
        "\nThe fitted scenario: `{}`",
        link::encode(&c.scenario)
    )
    .ok();
    for (role, title) in [
        (Role::Training, "Training (fitted)"),
        (Role::HeldOut, "Held out (predicted, not fitted)"),
        (
            Role::Infeasible,
            "Infeasible under the paper's own parameters (not fitted)",
        ),
    ] {
        writeln!(
            out,
            "\n### {title}\n\n| what | paper | sim | residual | note |\n|---|---:|---:|---:|---|"
        )
        .ok();
        for o in c.observations.iter().filter(|o| o.role == role) {
            row(&mut out, o);
        }
    }
    out.push_str("\n### The paper's trends at the fitted set\n\n| trend | holds | numbers |\n|---|---|---|\n");
    for t in &c.trends {
        writeln!(
            out,
            "| {} | {} | {} |",
            cell(t.claim),
            if t.holds { "yes" } else { "**no**" },
            cell(&t.detail)
        )
        .ok();
    }
    out
}

/// The observations of one role as a markdown table under `title`.
pub fn observation_table(out: &mut String, observations: &[Observation], role: Role, title: &str) {
    writeln!(
        out,
        "\n### {title}\n\n| what | paper | sim | residual | note |\n|---|---:|---:|---:|---|"
    )
    .ok();
    for o in observations.iter().filter(|o| o.role == role) {
        row(out, o);
    }
}

fn row(out: &mut String, o: &Observation) {
    // The paper's Joule row is compared under a reading of its units: show
    // the target in the simulation's units when it differs from the print.
    let paper = if o.target == o.paper {
        fmt(Some(o.paper))
    } else {
        format!("{} (read as {})", fmt(Some(o.paper)), fmt(Some(o.target)))
    };
    writeln!(
        out,
        "| {} | {paper} | {} | {} | {} |",
        cell(&o.what),
        fmt(Some(o.sim)),
        fmt(Some(o.residual)),
        cell(&o.note)
    )
    .ok();
}
