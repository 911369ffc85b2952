//! Table I: four bending angles × three controllers at the paper's
//! settings, beside the paper's numbers, with the paper's trends checked.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::figures::{fig11_scenario, PAPER_PHIS_DEG};
use crate::metrics::Metrics;
use crate::scenario::{ControllerKind, ExperimentKind, Scenario};
use crate::sim::run;

/// The controllers of Table I, in its order, with their keys.
pub const CONTROLLERS: [(ControllerKind, &str); 3] = [
    (ControllerKind::Twisting, "twisting"),
    (ControllerKind::Pid, "pid"),
    (ControllerKind::Adaptive, "adaptive"),
];

/// One row of the paper's Table I for one controller, at 0°, 90°, 180°, 360°.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PaperRow {
    /// Steady-state error, deg.
    pub sse_deg: [f64; 4],
    /// Overshoot, deg.
    pub overshoot_deg: [f64; 4],
    /// Rise time, s.
    pub rise_time_s: [f64; 4],
    /// ITAE, deg·s.
    pub itae_deg_s: [f64; 4],
    /// Joule effect, mA²·s.
    pub joule_ma2s: [f64; 4],
}

/// The paper's Table I, by controller (twisting, PID, adaptive).
// 6.28 is a measured ITAE, not an approximation of τ.
#[allow(clippy::approx_constant)]
pub const PAPER: [PaperRow; 3] = [
    PaperRow {
        sse_deg: [0.02, 0.23, 0.23, 0.23],
        overshoot_deg: [28.51, 24.46, 20.77, 1.08],
        rise_time_s: [0.10, 0.11, 0.12, 0.13],
        itae_deg_s: [3.52, 3.27, 2.84, 1.70],
        joule_ma2s: [3175.0, 3012.0, 2788.0, 1917.0],
    },
    PaperRow {
        sse_deg: [0.02, -0.21, 0.37, -1.66],
        overshoot_deg: [28.73, 26.01, 25.56, 24.60],
        rise_time_s: [0.05, 0.06, 0.06, 0.06],
        itae_deg_s: [1.22, 6.62, 6.28, 8.27],
        joule_ma2s: [20492.0, 19153.0, 20510.0, 18913.0],
    },
    PaperRow {
        sse_deg: [-0.07, 1.38, 1.51, 2.26],
        overshoot_deg: [47.75, 48.24, 47.14, 47.97],
        rise_time_s: [0.05, 0.05, 0.052, 0.054],
        itae_deg_s: [1.60, 7.30, 7.84, 11.19],
        joule_ma2s: [19000.0, 21353.0, 19857.0, 20962.0],
    },
];

/// The paper's σ (22) of the super-twisting observer and of the backward
/// difference, deg/s, at 0°, 90°, 180°, 360° (twisting runs).
pub const PAPER_SIGMA: [[f64; 4]; 2] = [
    [397.0, 166.0, 130.0, 144.0],
    [11967.0, 6205.0, 6635.0, 2611.0],
];

/// One simulated cell: a controller at a bending angle.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Cell {
    /// The controller's key.
    pub ctrl: &'static str,
    /// True bending angle, deg.
    pub phi_deg: f64,
    /// The simulated metrics.
    pub metrics: Metrics,
    /// The run's determinism digest.
    pub digest: String,
}

/// A trend the paper reports, checked on the simulation.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Trend {
    /// The claim, in words.
    pub claim: &'static str,
    /// Whether the simulation shows it.
    pub holds: bool,
    /// The simulated numbers behind the verdict.
    pub detail: String,
}

/// The simulated Table I.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Table1 {
    /// 12 cells, by controller then bending angle.
    pub cells: Vec<Cell>,
    /// The paper's trends, checked.
    pub trends: Vec<Trend>,
}

/// The Table I scenario: a 60° step from `base`, with `ctrl` at `phi_deg`.
/// φ_ref stays as in `base` (0° by default): the controller does not know
/// the bending, which is the robustness the paper tests.
pub fn scenario(base: &Scenario, ctrl: ControllerKind, phi_deg: f64) -> Scenario {
    let mut s = base.clone();
    s.exp = ExperimentKind::Step;
    s.ctrl = ctrl;
    s.phi_deg = phi_deg;
    s
}

/// Runs the 12 cells of Table I on top of `base` and checks the trends.
pub fn table1(base: &Scenario) -> Table1 {
    let mut cells = Vec::with_capacity(12);
    for (ctrl, key) in CONTROLLERS {
        for phi in PAPER_PHIS_DEG {
            let s = scenario(base, ctrl, phi);
            let traj = run(&s);
            cells.push(Cell {
                ctrl: key,
                phi_deg: phi,
                metrics: Metrics::of(&traj, &s),
                digest: traj.digest_hex(),
            });
        }
    }
    let trends = trends(&cells, base);
    Table1 { cells, trends }
}

impl Table1 {
    /// The cell of controller `ctrl` (its key) at column `i` (0°, 90°, 180°, 360°).
    pub fn cell(&self, ctrl: &str, i: usize) -> Option<&Cell> {
        self.cells.iter().filter(|c| c.ctrl == ctrl).nth(i)
    }
}

fn metric(cells: &[Cell], ctrl: &str, f: impl Fn(&Metrics) -> Option<f64>) -> [f64; 4] {
    let mut out = [f64::NAN; 4];
    for (slot, c) in out.iter_mut().zip(cells.iter().filter(|c| c.ctrl == ctrl)) {
        *slot = f(&c.metrics).unwrap_or(f64::NAN);
    }
    out
}

fn list(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.3}")).collect();
    parts.join(", ")
}

fn trends(cells: &[Cell], base: &Scenario) -> Vec<Trend> {
    let mut out = Vec::new();
    let pid_sse = metric(cells, "pid", |m| m.sse_deg.map(libm::fabs));
    out.push(Trend {
        claim: "PID's |steady-state error| grows with φ: at 360° at least 3× that at 0°",
        holds: pid_sse[3] >= 3.0 * pid_sse[0],
        detail: format!("|sse| at 0/90/180/360°: {} deg", list(&pid_sse)),
    });
    let tw_os = metric(cells, "twisting", |m| m.overshoot_deg);
    out.push(Trend {
        claim: "The twisting overshoot falls as φ grows",
        holds: tw_os.windows(2).all(|w| w[1] < w[0]),
        detail: format!("overshoot at 0/90/180/360°: {} deg", list(&tw_os)),
    });
    let tw_j = metric(cells, "twisting", |m| Some(m.joule_ma2s));
    let pid_j = metric(cells, "pid", |m| Some(m.joule_ma2s));
    let ratio: Vec<f64> = tw_j.iter().zip(&pid_j).map(|(a, b)| a / b).collect();
    out.push(Trend {
        claim:
            "Twisting's Joule loss is at most 25 % of PID's at every φ (the paper: 84–91 % lower)",
        holds: ratio.iter().all(|r| *r <= 0.25),
        detail: format!("twisting/PID Joule at 0/90/180/360°: {}", list(&ratio)),
    });
    let sig_obs = metric(cells, "twisting", |m| Some(m.sigma_obs_deg_s));
    let sig_bd = metric(cells, "twisting", |m| Some(m.sigma_bd_deg_s));
    let sig_ratio: Vec<f64> = sig_obs.iter().zip(&sig_bd).map(|(a, b)| a / b).collect();
    out.push(Trend {
        claim: "The super-twisting σ is at most 6 % of the backward-difference σ (the paper: over 94 % lower)",
        holds: sig_ratio.iter().all(|r| *r <= 0.06),
        detail: format!(
            "σ observer / σ backward difference at 0/90/180/360°: {} ({} vs {} deg/s)",
            list(&sig_ratio),
            list(&sig_obs),
            list(&sig_bd)
        ),
    });
    let tw_rise = metric(cells, "twisting", |m| m.rise_time_s);
    let pid_rise = metric(cells, "pid", |m| m.rise_time_s);
    out.push(Trend {
        claim: "PID rises faster than twisting",
        holds: pid_rise.iter().zip(&tw_rise).all(|(p, t)| p < t),
        detail: format!(
            "rise time PID {} s, twisting {} s",
            list(&pid_rise),
            list(&tw_rise)
        ),
    });
    let mae = |load| {
        let s = fig11_scenario(base, 90.0, load);
        Metrics::of(&run(&s), &s).mae_deg.unwrap_or(f64::NAN)
    };
    let (free, loaded) = (mae(0.0), mae(0.25));
    out.push(Trend {
        claim: "At 1 Hz and φ = 90°, the sine error is under 2° with no load and grows by under 1° with 0.25 kg",
        holds: free < 2.0 && loaded - free < 1.0,
        detail: format!("mean |error| {free:.3}° with no load, {loaded:.3}° with 0.25 kg"),
    });
    out
}
