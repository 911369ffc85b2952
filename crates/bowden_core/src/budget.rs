//! What one command may cost, in plant sub-steps, whatever its link says.
//!
//! A link bounds one run ([`crate::link::MAX_PLANT_STEPS`]), but Table I runs
//! fourteen, Fig. 6 forty-eight with durations of their own, and a
//! calibration thousands. Each command's total is computed here from its
//! scenario before anything runs, and a command over its budget is refused
//! at once, with a message that names the keys that make it costly and what
//! would bring it under.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;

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
/// The default calibration's bound is about 1.2 × 10⁹.
pub const MAX_CALIBRATION_STEPS: f64 = 2.0e9;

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
}

impl Command<'_> {
    fn name(&self) -> String {
        match self {
            Self::Run => "run".into(),
            Self::Table1 => "table1".into(),
            Self::Figure(name) => format!("figure {name}"),
            Self::Calibrate(_) => "calibrate".into(),
        }
    }

    fn budget(&self) -> f64 {
        match self {
            Self::Calibrate(_) => MAX_CALIBRATION_STEPS,
            _ => MAX_COMMAND_STEPS,
        }
    }
}

/// The sub-steps of Table I's 12 step cells and its trend's 2 sine runs.
fn table1_steps(base: &Scenario) -> f64 {
    let mut steps = 0.0;
    for (ctrl, _) in table1::CONTROLLERS {
        for phi in PAPER_PHIS_DEG {
            steps += plant_steps_bound(&table1::scenario(base, ctrl, phi));
        }
    }
    steps + plant_steps_bound(&fig11_scenario(base, 90.0, 0.0)) * 2.0
}

/// The sub-steps of one evaluation of the calibration's training objective:
/// the twisting and PID cells and Fig. 6 at 2 and 10 Hz.
fn objective_steps(base: &Scenario) -> f64 {
    let mut steps = 0.0;
    for ctrl in [ControllerKind::Twisting, ControllerKind::Pid] {
        for phi in PAPER_PHIS_DEG {
            steps += plant_steps_bound(&table1::scenario(base, ctrl, phi));
        }
    }
    for phi in PAPER_PHIS_DEG {
        for f in [2.0, 10.0] {
            steps += plant_steps_bound(&amplitude_ratio_scenario(base, phi, f));
        }
    }
    steps
}

/// An upper bound on the plant sub-steps `command` takes on `base`.
///
/// ```
/// use bowden_core::budget::{steps, Command, MAX_COMMAND_STEPS};
/// use bowden_core::Scenario;
/// let s = Scenario::default();
/// assert!(steps(Command::Table1, &s) < MAX_COMMAND_STEPS);
/// assert_eq!(steps(Command::Figure("fig3"), &s), 0.0);
/// ```
pub fn steps(command: Command<'_>, base: &Scenario) -> f64 {
    match command {
        Command::Run => plant_steps_bound(base),
        Command::Table1 => table1_steps(base),
        Command::Figure("fig6") => PAPER_PHIS_DEG
            .iter()
            .flat_map(|&phi| FIG6_FREQS_HZ.iter().map(move |&f| (phi, f)))
            .map(|(phi, f)| plant_steps_bound(&amplitude_ratio_scenario(base, phi, f)))
            .sum(),
        Command::Figure("fig11") => FIG11_PAPER
            .iter()
            .map(|&(phi, load, _)| plant_steps_bound(&fig11_scenario(base, phi, load)))
            .sum(),
        // Figs. 2, 3 and 4 are closed forms and phase portraits: no plant.
        Command::Figure(_) => 0.0,
        Command::Calibrate(options) => {
            let n = options.fit.len() as f64;
            // The Halton points and the base, then each descent: at most
            // patience · (n + 1) residual evaluations, each with at most one
            // Jacobian of n more; then the final observations and Table I.
            let descents = options.descents.max(1) as f64;
            let evaluations = (options.samples + 1) as f64
                + descents * options.solver.patience as f64 * (n + 1.0) * (n + 1.0);
            evaluations * objective_steps(base) + 2.0 * table1_steps(base)
        }
    }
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
            "`{}` would integrate {:.2e} plant sub-steps here, over the {:.0e} it may take",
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
/// assert!(check(Command::Table1, &link::decode("v=2").unwrap()).is_ok());
/// let costly = link::decode("v=2&dur_s=60&plant_dt_ms=0.01").unwrap();
/// let err = check(Command::Table1, &costly).unwrap_err().to_string();
/// assert!(err.contains("`dur_s` = 60 (default 3)") && err.contains("`plant_dt_ms` = 0.01"));
/// ```
pub fn check(command: Command<'_>, base: &Scenario) -> Result<(), OverBudget> {
    let total = steps(command, base);
    let budget = command.budget();
    if total <= budget {
        return Ok(());
    }
    let defaults = Scenario::default();
    // The keys that set the step count: a longer run (Fig. 6 sets its own),
    // a shorter control period, a finer plant step.
    let mut costly = Vec::new();
    if !matches!(command, Command::Figure("fig6")) && base.dur_s > defaults.dur_s {
        costly.push(("dur_s", base.dur_s, defaults.dur_s));
    }
    if base.h_ms < defaults.h_ms {
        costly.push(("h_ms", base.h_ms, defaults.h_ms));
    }
    if base.plant_dt_ms < defaults.plant_dt_ms {
        costly.push(("plant_dt_ms", base.plant_dt_ms, defaults.plant_dt_ms));
    }
    let factor = total / budget;
    let coarser = base.plant_dt_ms * factor;
    let remedy = if let Command::Calibrate(options) = command {
        format!(
            "about {:.0} Halton points (--samples) at these settings, or a coarser plant step",
            libm::floor(options.samples as f64 / factor)
        )
    } else if coarser <= 1.0 && base.plant_dt_ms < defaults.plant_dt_ms {
        let shorter = if matches!(command, Command::Figure("fig6")) {
            ""
        } else {
            ", or a shorter run"
        };
        format!("`plant_dt_ms` ≥ {coarser:.3} at these settings{shorter}")
    } else if !matches!(command, Command::Figure("fig6")) && base.dur_s > defaults.dur_s {
        format!("`dur_s` ≤ {:.2} at these settings", base.dur_s / factor)
    } else {
        "a coarser plant step or a longer control period".into()
    };
    Err(OverBudget {
        command: command.name(),
        steps: total,
        budget,
        costly,
        remedy,
    })
}
