//! What one command may cost, in plant sub-steps, whatever its link says.
//!
//! A link bounds one run ([`crate::link::MAX_PLANT_STEPS`]), but Table I runs
//! fourteen, Fig. 6 forty-eight with durations of their own, and a
//! calibration thousands. Each command's total is computed here from its
//! scenario before anything runs, and a command over its budget is refused
//! at once, with a message that names the keys that make it costly and what
//! would bring it under. A control period (controller, observer, one
//! recorded sample) counts as [`PERIOD_COST`] sub-steps, so that a short
//! control period with few sub-steps is not under-counted.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;
use core::ops::Add;

use crate::calibrate::CalibrationOptions;
use crate::figures::{
    amplitude_ratio_scenario, fig11_scenario, FIG11_PAPER, FIG6_FREQS_HZ, PAPER_PHIS_DEG,
};
use crate::link::plant_steps_bound;
use crate::scenario::{ControllerKind, Scenario};
use crate::table1;

/// The most plant sub-steps one command other than a calibration may take:
/// about 1.3 s natively at the 25 ns a sub-step of the slowest cells.
pub const MAX_COMMAND_STEPS: f64 = 5.0e7;

/// The most plant sub-steps a calibration may take: about 50 s natively.
/// The default calibration's bound is about 1.5 × 10⁹.
pub const MAX_CALIBRATION_STEPS: f64 = 2.0e9;

/// The most plant sub-steps a tune may take: about 12 s natively. The
/// default 4-angle tune takes about 6 × 10⁷.
pub const MAX_TUNE_STEPS: f64 = 5.0e8;

/// What a control period costs beside its sub-steps, counted in sub-steps.
/// Measured natively (docs/BENCHMARKS.md): a 60 s run at `h_ms` = 0.1 with
/// one sub-step a period took about 270 ns a period, and one at `h_ms` = 5
/// with 500 sub-steps a period about 24 ns a sub-step.
pub const PERIOD_COST: f64 = 12.0;

/// A command's work: its plant sub-steps and its control periods.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cost {
    /// Plant sub-steps, at most.
    pub substeps: f64,
    /// Control periods, at most.
    pub periods: f64,
}

impl Cost {
    /// One run of `s`.
    pub fn of_run(s: &Scenario) -> Self {
        Self {
            substeps: plant_steps_bound(s),
            periods: s.dur_s * 1e3 / s.h_ms + 1.0,
        }
    }

    /// The whole, in sub-steps: a period counts as [`PERIOD_COST`].
    pub fn total(&self) -> f64 {
        self.substeps + PERIOD_COST * self.periods
    }

    fn times(self, k: f64) -> Self {
        Self {
            substeps: self.substeps * k,
            periods: self.periods * k,
        }
    }
}

impl Add for Cost {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Self {
            substeps: self.substeps + other.substeps,
            periods: self.periods + other.periods,
        }
    }
}

impl core::iter::Sum for Cost {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), Add::add)
    }
}

/// A command whose cost is bounded here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command<'a> {
    /// One run of the scenario.
    Run,
    /// Table I on top of the scenario.
    Table1,
    /// One of the paper's figures (`fig2`, `fig3`, `fig4`, `fig6`, `fig11`).
    Figure(&'a str),
    /// A calibration with these options on top of the scenario.
    Calibrate(&'a CalibrationOptions),
    /// A tune of this many step runs of the scenario, at most
    /// ([`crate::tune::Tuner::runs_bound`]).
    Tune(usize),
}

impl Command<'_> {
    fn name(&self) -> String {
        match self {
            Self::Run => "run".into(),
            Self::Table1 => "table1".into(),
            Self::Figure(name) => format!("figure {name}"),
            Self::Calibrate(_) => "calibrate".into(),
            Self::Tune(_) => "tune".into(),
        }
    }

    fn budget(&self) -> f64 {
        match self {
            Self::Calibrate(_) => MAX_CALIBRATION_STEPS,
            Self::Tune(_) => MAX_TUNE_STEPS,
            _ => MAX_COMMAND_STEPS,
        }
    }
}

/// Table I's 12 step cells and its trend's 2 sine runs.
fn table1_cost(base: &Scenario) -> Cost {
    let mut cost = Cost::default();
    for (ctrl, _) in table1::CONTROLLERS {
        for phi in PAPER_PHIS_DEG {
            cost = cost + Cost::of_run(&table1::scenario(base, ctrl, phi));
        }
    }
    cost + Cost::of_run(&fig11_scenario(base, 90.0, 0.0)).times(2.0)
}

/// One evaluation of the calibration's training objective: the twisting
/// and PID cells and Fig. 6 at 2 and 10 Hz.
fn objective_cost(base: &Scenario) -> Cost {
    let mut cost = Cost::default();
    for ctrl in [ControllerKind::Twisting, ControllerKind::Pid] {
        for phi in PAPER_PHIS_DEG {
            cost = cost + Cost::of_run(&table1::scenario(base, ctrl, phi));
        }
    }
    for phi in PAPER_PHIS_DEG {
        for f in [2.0, 10.0] {
            cost = cost + Cost::of_run(&amplitude_ratio_scenario(base, phi, f));
        }
    }
    cost
}

/// An upper bound on the work `command` does on `base`.
pub fn cost(command: Command<'_>, base: &Scenario) -> Cost {
    match command {
        Command::Run => Cost::of_run(base),
        Command::Table1 => table1_cost(base),
        // Every run at the link's own sub-step: `fig6` takes a coarser one
        // for its slow sines (`figures::fig6_scenario`), so this bounds it,
        // and the steps a refusal names keep their meaning.
        Command::Figure("fig6") => PAPER_PHIS_DEG
            .iter()
            .flat_map(|&phi| FIG6_FREQS_HZ.iter().map(move |&f| (phi, f)))
            .map(|(phi, f)| Cost::of_run(&amplitude_ratio_scenario(base, phi, f)))
            .sum(),
        Command::Figure("fig11") => FIG11_PAPER
            .iter()
            .map(|&(phi, load, _)| Cost::of_run(&fig11_scenario(base, phi, load)))
            .sum(),
        // Figs. 2, 3 and 4 are closed forms and phase portraits: no plant.
        Command::Figure(_) => Cost::default(),
        Command::Calibrate(options) => {
            let n = options.fit.len() as f64;
            // The Halton points and the base, then each descent: at most
            // patience · (n + 1) residual evaluations, each with at most one
            // Jacobian of n more; then the final observations and Table I.
            let descents = options.descents.max(1) as f64;
            let evaluations = (options.samples + 1) as f64
                + descents * options.solver.patience as f64 * (n + 1.0) * (n + 1.0);
            objective_cost(base).times(evaluations) + table1_cost(base).times(2.0)
        }
        // Every run of a tune is a step run of the base's length and steps.
        Command::Tune(runs) => Cost::of_run(base).times(runs as f64),
    }
}

/// An upper bound on the work `command` does on `base`, in sub-steps (a
/// control period counting as [`PERIOD_COST`]).
///
/// ```
/// use bowden_core::budget::{steps, Command, MAX_COMMAND_STEPS};
/// use bowden_core::Scenario;
/// let s = Scenario::default();
/// assert!(steps(Command::Table1, &s) < MAX_COMMAND_STEPS);
/// assert_eq!(steps(Command::Figure("fig3"), &s), 0.0);
/// ```
pub fn steps(command: Command<'_>, base: &Scenario) -> f64 {
    cost(command, base).total()
}

/// A command over its budget.
#[derive(Clone, Debug, PartialEq)]
pub struct OverBudget {
    /// The command, as the CLI names it.
    pub command: String,
    /// Its sub-steps on this scenario.
    pub steps: f64,
    /// Its budget.
    pub budget: f64,
    /// The keys that make it costlier than at the defaults, with their
    /// values and defaults.
    pub costly: Vec<(&'static str, f64, f64)>,
    /// What would bring it under, as one phrase.
    pub remedy: String,
}

impl fmt::Display for OverBudget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` would take the work of {:.2e} plant sub-steps here (a control period \
             counts as {PERIOD_COST}), over the {:.0e} it may take",
            self.command, self.steps, self.budget
        )?;
        if !self.costly.is_empty() {
            write!(f, "; costly:")?;
            for (i, (key, value, default)) in self.costly.iter().enumerate() {
                let sep = if i == 0 { " " } else { ", " };
                write!(f, "{sep}`{key}` = {value} (default {default})")?;
            }
        }
        write!(f, "; allowed: {}", self.remedy)
    }
}

impl core::error::Error for OverBudget {}

/// Refuses `command` on `base` if it would take more sub-steps than its
/// budget, naming what makes it costly.
///
/// ```
/// use bowden_core::budget::{check, Command};
/// use bowden_core::link;
/// assert!(check(Command::Table1, &link::decode("v=3").unwrap()).is_ok());
/// let costly = link::decode("v=3&dur_s=60&plant_dt_ms=0.01").unwrap();
/// let err = check(Command::Table1, &costly).unwrap_err().to_string();
/// assert!(err.contains("`dur_s` = 60 (default 3)") && err.contains("`plant_dt_ms` = 0.01"));
/// ```
pub fn check(command: Command<'_>, base: &Scenario) -> Result<(), OverBudget> {
    let work = cost(command, base);
    let total = work.total();
    let budget = command.budget();
    if total <= budget {
        return Ok(());
    }
    let defaults = Scenario::default();
    let sets_own_duration = matches!(command, Command::Figure("fig6"));
    // The keys that set the work: a longer run (Fig. 6 sets its own), a
    // shorter control period, a finer plant step.
    let mut costly = Vec::new();
    if !sets_own_duration && base.dur_s > defaults.dur_s {
        costly.push(("dur_s", base.dur_s, defaults.dur_s));
    }
    if base.h_ms < defaults.h_ms {
        costly.push(("h_ms", base.h_ms, defaults.h_ms));
    }
    if base.plant_dt_ms < defaults.plant_dt_ms {
        costly.push(("plant_dt_ms", base.plant_dt_ms, defaults.plant_dt_ms));
    }
    let factor = total / budget;
    let remedy = if let Command::Calibrate(options) = command {
        format!(
            "about {:.0} Halton points (--samples) at these settings, or a coarser plant step",
            crate::math::floor(options.samples as f64 / factor)
        )
    } else {
        let shorter_run = if sets_own_duration {
            ""
        } else {
            ", or a shorter run"
        };
        match fix(command, base, sets_own_duration) {
            Some(fix) if fix.starts_with("`dur_s`") => format!("{fix} at these settings"),
            Some(fix) => format!("{fix} at these settings{shorter_run}"),
            None => "a coarser plant step or a longer control period".into(),
        }
    };
    Err(OverBudget {
        command: command.name(),
        steps: total,
        budget,
        costly,
        remedy,
    })
}

/// One key's value that brings `command` under its budget: `guess` first,
/// then `next(guess)` while still over, up to `limit`; checked by computing
/// the cost again, so the value named is enough.
fn enough(
    command: Command<'_>,
    base: &Scenario,
    set: fn(&mut Scenario, f64),
    mut guess: f64,
    next: fn(f64) -> f64,
    within: impl Fn(f64) -> bool,
) -> Option<f64> {
    for _ in 0..200 {
        if !guess.is_finite() || !within(guess) {
            return None;
        }
        let mut s = base.clone();
        set(&mut s, guess);
        if cost(command, &s).total() <= command.budget() {
            return Some(guess);
        }
        guess = next(guess);
    }
    None
}

/// Rounded up to 0.001, and down to 0.01.
fn up(x: f64) -> f64 {
    libm::ceil(x * 1e3 - 1e-9) / 1e3
}
fn down(x: f64) -> f64 {
    crate::math::floor(x * 1e2 + 1e-9) / 1e2
}

/// What would bring `command` under its budget on `base`, as one phrase:
/// a coarser plant step, a longer control period, a shorter run, or the
/// default control period and a coarser plant step.
fn fix(command: Command<'_>, base: &Scenario, sets_own_duration: bool) -> Option<String> {
    let defaults = Scenario::default();
    let budget = command.budget();
    let work = cost(command, base);
    // A period's first sub-step and its own cost scale with 1/h_ms; the
    // rest of its sub-steps with 1/plant_dt_ms (and hardly with h_ms): what
    // is left for each part once the other is paid gives the first guess.
    let per_period = (1.0 + PERIOD_COST) * work.periods;
    let finer = work.substeps - work.periods;
    let dt_for = |s: &Scenario, work: Cost| {
        let per_period = (1.0 + PERIOD_COST) * work.periods;
        let left = budget - per_period;
        (left > 0.0).then(|| up(s.plant_dt_ms * (work.substeps - work.periods) / left))
    };
    let set_dt: fn(&mut Scenario, f64) = |s, v| s.plant_dt_ms = v;
    let set_h: fn(&mut Scenario, f64) = |s, v| s.h_ms = v;
    let set_dur: fn(&mut Scenario, f64) = |s, v| s.dur_s = v;
    let coarser_step = |x: f64| up(x * 1.01 + 1e-3);
    if base.plant_dt_ms < defaults.plant_dt_ms {
        let h = base.h_ms;
        if let Some(dt) = dt_for(base, work)
            .and_then(|g| enough(command, base, set_dt, g, coarser_step, |v| v <= h.min(1.0)))
        {
            return Some(format!("`plant_dt_ms` ≥ {dt}"));
        }
    }
    if base.h_ms < defaults.h_ms && budget > finer {
        let guess = up(base.h_ms * per_period / (budget - finer));
        if let Some(h) = enough(command, base, set_h, guess, coarser_step, |v| {
            v <= defaults.h_ms
        }) {
            return Some(format!("`h_ms` ≥ {h}"));
        }
    }
    if !sets_own_duration && base.dur_s > defaults.dur_s {
        let guess = down(base.dur_s * budget / work.total());
        if let Some(dur) = enough(
            command,
            base,
            set_dur,
            guess,
            |x| down(x * 0.99 - 1e-2),
            |v| v >= defaults.dur_s,
        ) {
            return Some(format!("`dur_s` ≤ {dur}"));
        }
    }
    if base.h_ms < defaults.h_ms && base.plant_dt_ms < defaults.plant_dt_ms {
        // Neither alone: the default control period, and then the step.
        let mut s = base.clone();
        s.h_ms = defaults.h_ms;
        let h = defaults.h_ms;
        if let Some(dt) = dt_for(&s, cost(command, &s))
            .and_then(|g| enough(command, &s, set_dt, g, coarser_step, |v| v <= h.min(1.0)))
        {
            return Some(format!("`h_ms` ≥ {h} and `plant_dt_ms` ≥ {dt}"));
        }
    }
    None
}
