//! Calibration of the plant to the paper's own measurements.
//!
//! The paper gives the geometry, the inertias, μ and the gains, but not the
//! friction beyond the capstan law, the cable's stiffness and damping, the
//! motor's rotor, the encoder's noise or its loop's timing. This module fits those to a *training* subset of the
//! paper's published numbers with one documented objective, and reports the
//! rest, held out, as predictions:
//!
//! - **Training:** Table I's twisting and PID cells (steady-state error,
//!   overshoot, rise time, ITAE, Joule), the twisting runs' observer σ (22),
//!   and what Sec. V-B says of Fig. 6 (+8 % at 10 Hz and 360°, within ±6 %
//!   at 10 Hz for the other bends, within ±3.5 % at 2 Hz).
//! - **Held out:** the adaptive column, Fig. 11's six sine errors, the
//!   backward difference's σ and Fig. 2's disturbance.
//! - **Infeasible:** cells that the paper's own stated parameters rule out,
//!   each with its one-line argument (for example a 0.05 s rise, which needs
//!   more than 2.5 N·m on the stated inertia). They are reported, not fitted.
//!
//! Each residual is the gap between the simulation and the paper divided by a
//! tolerance of its kind ([`Tolerance`]), on a log scale for quantities that
//! span decades, and the fit minimises half their sum of squares
//! ([`crate::identify::fit`]). One parameter set serves every φ.

use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use core::fmt;

use crate::figures::{amplitude_ratio_pct, fig11_scenario, FIG11_PAPER, PAPER_PHIS_DEG};
use crate::identify::{fit, Bounded, Fit, FitError, FitOptions, Scale};
use crate::math::deg_to_rad;
use crate::metrics::Metrics;
use crate::params::{ParamKind, ParamSpec};
use crate::plant::PlantParams;
use crate::scenario::{ControllerKind, Scenario};
use crate::sim::run;
use crate::table1::{self, threshold, Trend, PAPER, PAPER_SIGMA};
use crate::text::Shown;

/// The parameters fitted by default, with their bounds and scales. The
/// physical justification of each bound is in the parameter's doc in
/// [`crate::PARAMS`].
pub fn default_fit() -> Vec<Bounded> {
    vec![
        Bounded::linear("f0_n", 0.0, 30.0),
        Bounded::linear("pre_friction", 0.0, 1.0),
        Bounded::linear("coulomb0_nm", 0.0, 0.1),
        Bounded::linear("stiction_ratio", 1.0, 1.5),
        Bounded::log("stribeck_rad_s", 0.002, 0.2),
        Bounded::log("visc0_nms_per_rad", 0.0001, 0.05),
        Bounded::log("visc1_nms_per_rad", 0.0001, 0.2),
        Bounded::log("k_cable_nm_per_rad", 100.0, 2000.0),
        Bounded::log("c_cable_nms_per_rad", 0.01, 2.0),
        Bounded::linear("backlash_deg", 0.0, 0.35),
        Bounded::linear("noise_counts", 0.0, 1.5),
        Bounded::linear("rotor_kgm2", 0.0, 0.002),
        Bounded::linear("jitter_ms", 0.0, 2.0),
    ]
}

/// The bounds of `key` as `bowden calibrate --fit` and the page take it: its
/// default bounds if [`default_fit`] lists it, else its whole range from
/// the parameter table; `None` for a key that is not a numeric parameter.
pub fn bounds_of(key: &str) -> Option<Bounded> {
    if let Some(b) = default_fit().into_iter().find(|b| b.key == key) {
        return Some(b);
    }
    match ParamSpec::find(key).map(|p| p.kind) {
        Some(ParamKind::Number { min, max, .. }) => Some(Bounded::linear(key, min, max)),
        _ => None,
    }
}

/// The parameters to fit from a comma-separated list of keys (empty: the
/// default fit), each with [`bounds_of`], checked by [`check_fit`].
pub fn fit_of_keys(keys: &str) -> Result<Vec<Bounded>, CalibrationError> {
    let fit = if keys.trim().is_empty() {
        default_fit()
    } else {
        keys.split(',')
            .map(|key| {
                let key = key.trim();
                bounds_of(key).ok_or_else(|| CalibrationError::UnknownKey { key: key.into() })
            })
            .collect::<Result<Vec<_>, _>>()?
    };
    check_fit(&fit)?;
    Ok(fit)
}

/// How the paper's overshoot row is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OvershootReading {
    /// Degrees past the 60° target, as the row's label says.
    Degrees,
    /// Percent of the 60° step.
    PercentOfStep,
}

/// How the paper's Joule row (labelled mA²·s) is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JouleReading {
    /// mA²·s, as labelled.
    MilliampSquaredSeconds,
    /// Σ i² Δt with i in A and Δt counted in ms: A²·ms, 1000 times mA²·s.
    AmpSquaredMilliseconds,
}

/// The readings of the paper's units that the comparison uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Readings {
    /// The overshoot row.
    pub overshoot: OvershootReading,
    /// The Joule row.
    pub joule: JouleReading,
    /// Whether the comparisons the paper states in words between trained
    /// cells (the trends of Table I whose cells are all trained) are rows of
    /// the objective too, zero while each holds ([`trend_rows`]). Off for
    /// the defaults' fit; `bowden calibrate --trend-rows` turns it on.
    pub trend_rows: bool,
}

impl Default for Readings {
    /// The readings the numbers support (`docs/REPRODUCTION.md`).
    fn default() -> Self {
        Self {
            overshoot: OvershootReading::PercentOfStep,
            joule: JouleReading::AmpSquaredMilliseconds,
            trend_rows: false,
        }
    }
}

/// The tolerance of each kind of residual: the gap that counts as one unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance;

impl Tolerance {
    /// |steady-state error|, deg, plus [`Tolerance::SSE_SHARE`] of the
    /// paper's value: where a joint sticks is the least repeatable number of
    /// a run.
    pub const SSE_DEG: f64 = 0.1;
    /// The share of the paper's |steady-state error| added to its tolerance.
    pub const SSE_SHARE: f64 = 0.25;
    /// Overshoot, deg.
    pub const OVERSHOOT_DEG: f64 = 3.0;
    /// Rise time, as a log ratio (10 %).
    pub const RISE_LOG: f64 = 0.1;
    /// ITAE, as a log ratio.
    pub const ITAE_LOG: f64 = 0.3;
    /// Joule, as a log ratio.
    pub const JOULE_LOG: f64 = 0.3;
    /// ITAE at φ > 0 as a ratio to the same controller's at 0°, as a log
    /// ratio: how a controller degrades with the bend is the paper's point,
    /// so it weighs more than the level.
    pub const ITAE_TREND_LOG: f64 = 0.2;
    /// A comparison the paper states between trained cells (a trend), as a
    /// log ratio past its threshold: 10 %.
    pub const TREND_LOG: f64 = 0.1;
    /// σ (22), as a log ratio.
    pub const SIGMA_LOG: f64 = 0.5;
    /// Fig. 6 amplitude ratio, percentage points.
    pub const RATIO_PCT: f64 = 1.0;
    /// Fig. 11 mean error, as a log ratio.
    pub const MAE_LOG: f64 = 0.3;
}

/// What part an observation plays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Role {
    /// Fitted.
    Training,
    /// Not fitted: a prediction of the calibrated model.
    HeldOut,
    /// Not fitted: the paper's own parameters rule it out.
    Infeasible,
}

/// How an observation's residual is formed.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Form {
    /// (sim − target) / tol.
    Linear(f64),
    /// (|sim| − |target|) / tol.
    Magnitude(f64),
    /// ln(sim / target) / tol.
    Log(f64),
    /// The distance of sim outside [lo, hi], / tol.
    Band(f64, f64, f64),
    /// ln((sim / sim0) / (target / target0)) / tol: the growth from a
    /// reference cell rather than the level.
    GrowthFrom {
        /// The tolerance of the log ratio.
        tol: f64,
        /// The simulated reference.
        sim0: f64,
        /// The paper's reference.
        target0: f64,
    },
}

impl Form {
    fn residual(self, sim: f64, target: f64) -> f64 {
        match self {
            Self::Linear(tol) => (sim - target) / tol,
            Self::Magnitude(tol) => (libm::fabs(sim) - libm::fabs(target)) / tol,
            Self::Log(tol) => libm::log(sim.max(1e-9) / target) / tol,
            Self::GrowthFrom { tol, sim0, target0 } => {
                libm::log((sim / sim0.max(1e-9)).max(1e-9) / (target / target0)) / tol
            }
            Self::Band(lo, hi, tol) => {
                if sim < lo {
                    (sim - lo) / tol
                } else if sim > hi {
                    (sim - hi) / tol
                } else {
                    0.0
                }
            }
        }
    }
}

/// One of the paper's numbers beside the simulation's.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Observation {
    /// What it is, with its unit.
    pub what: String,
    /// The paper's number as printed (a band's edges for Fig. 6's ranges:
    /// see `target`).
    pub paper: f64,
    /// The paper's number in the simulation's units, under the readings.
    pub target: f64,
    /// The simulated value.
    pub sim: f64,
    /// The residual, in tolerances: 0 on target.
    pub residual: f64,
    /// Training, held out, or infeasible.
    pub role: Role,
    /// Why an infeasible cell cannot be reproduced; how a band is read.
    pub note: String,
}

/// The step of Table I, deg.
const STEP_DEG: f64 = 60.0;

/// The shortest 10–90 % rise of a `step_deg` step from rest with the torque
/// `tau_max_nm` on the inertia `inertia_kgm2`: full torque all the way.
pub fn fastest_rise_s(step_deg: f64, tau_max_nm: f64, inertia_kgm2: f64) -> f64 {
    let a = tau_max_nm / inertia_kgm2;
    let x = deg_to_rad(step_deg);
    crate::math::sqrt(2.0 * 0.9 * x / a) - crate::math::sqrt(2.0 * 0.1 * x / a)
}

/// The torque a PID with the scenario's gains pushes with at rest `err_deg`
/// off (its integral left out), N·m.
fn pid_push_nm(s: &Scenario, err_deg: f64) -> f64 {
    s.kp * deg_to_rad(libm::fabs(err_deg)) * s.pid_units.torque_per_si_unit(s.kt_nm_per_a, s.gear)
}

/// Every observation at the scenario `s`: Table I's twisting and PID cells,
/// σ, Fig. 6 (training); the adaptive cells, Fig. 11, σ of the backward
/// difference and Fig. 2 (held out); and the infeasible cells.
pub fn observations(s: &Scenario, readings: Readings) -> Vec<Observation> {
    collect(s, readings, true)
}

/// The training cost ½Σr² at `s` (infinite if a residual is not finite).
pub fn training_cost(s: &Scenario, readings: Readings) -> f64 {
    cost(&training_residuals(s, readings))
}

/// The training residuals at `s`, in a fixed order.
pub fn training_residuals(s: &Scenario, readings: Readings) -> Vec<f64> {
    collect(s, readings, false)
        .iter()
        .filter(|o| o.role == Role::Training)
        .map(|o| o.residual)
        .collect()
}

/// The observations at `s`; the held-out ones only with `held_out` (the
/// training objective leaves out their runs).
fn collect(s: &Scenario, readings: Readings, held_out: bool) -> Vec<Observation> {
    let mut out = Vec::new();
    let mut push = |what: String, paper: f64, target: f64, sim: f64, form: Form, role, note| {
        out.push(Observation {
            residual: form.residual(sim, target),
            what,
            paper,
            target,
            sim,
            role,
            note,
        });
    };
    let rise_floor = fastest_rise_s(STEP_DEG, s.tau_max_nm, s.im_kgm2 + s.is_kgm2);
    let controllers: &[(ControllerKind, &str, usize)] = if held_out {
        &[
            (ControllerKind::Twisting, "twisting", 0),
            (ControllerKind::Pid, "pid", 1),
            (ControllerKind::Adaptive, "adaptive", 2),
        ]
    } else {
        &[
            (ControllerKind::Twisting, "twisting", 0),
            (ControllerKind::Pid, "pid", 1),
        ]
    };
    // Each trained controller's metrics at each bend, for the trend rows.
    let mut cells: [[Option<Metrics>; 4]; 2] = [[None; 4]; 2];
    for &(ctrl, key, row) in controllers {
        let paper = PAPER[row];
        let mut itae_at_0 = f64::NAN;
        let role = if ctrl == ControllerKind::Adaptive {
            Role::HeldOut
        } else {
            Role::Training
        };
        for (i, phi) in PAPER_PHIS_DEG.into_iter().enumerate() {
            let cell = table1::scenario(s, ctrl, phi);
            let traj = run(&cell);
            let m = Metrics::of(&traj, &cell);
            if row < 2 {
                cells[row][i] = Some(m);
            }
            let at = |name: &str, unit: &str| format!("{key} {name} at φ = {phi}° ({unit})");

            let sse = m.sse_deg.unwrap_or(f64::NAN);
            let (sse_role, sse_note) = if ctrl == ControllerKind::Pid
                && pid_push_nm(s, paper.sse_deg[i]) > s.tau_max_nm
            {
                (
                    Role::Infeasible,
                    format!(
                        "at rest {}° off, the PID pushes Kp·e = {:.2} N·m, more than the {} N·m it broke away from 0° with: a joint stuck under it could not have moved",
                        libm::fabs(paper.sse_deg[i]),
                        pid_push_nm(s, paper.sse_deg[i]),
                        s.tau_max_nm
                    ),
                )
            } else {
                (role, String::new())
            };
            push(
                at("|steady-state error|", "deg"),
                paper.sse_deg[i],
                paper.sse_deg[i],
                sse,
                Form::Magnitude(
                    Tolerance::SSE_DEG + Tolerance::SSE_SHARE * libm::fabs(paper.sse_deg[i]),
                ),
                sse_role,
                sse_note,
            );

            let os_target = match readings.overshoot {
                OvershootReading::Degrees => paper.overshoot_deg[i],
                OvershootReading::PercentOfStep => paper.overshoot_deg[i] / 100.0 * STEP_DEG,
            };
            push(
                at("overshoot", "deg"),
                paper.overshoot_deg[i],
                os_target,
                m.overshoot_deg.unwrap_or(f64::NAN),
                Form::Linear(Tolerance::OVERSHOOT_DEG),
                role,
                String::new(),
            );

            let rise = m.rise_time_s.unwrap_or(s.dur_s);
            let (rise_role, rise_note) = if paper.rise_time_s[i] < rise_floor {
                (
                    Role::Infeasible,
                    format!(
                        "a 10–90 % rise of the 60° step in {} s needs more than {} N·m on I ≥ {:.4} kg·m²: full torque all the way takes {:.3} s",
                        paper.rise_time_s[i],
                        s.tau_max_nm,
                        s.im_kgm2 + s.is_kgm2,
                        rise_floor
                    ),
                )
            } else {
                (role, String::new())
            };
            push(
                at("rise time", "s"),
                paper.rise_time_s[i],
                paper.rise_time_s[i],
                rise,
                Form::Log(Tolerance::RISE_LOG),
                rise_role,
                rise_note,
            );

            if i == 0 {
                itae_at_0 = m.itae_deg_s;
                push(
                    at("ITAE", "deg·s"),
                    paper.itae_deg_s[i],
                    paper.itae_deg_s[i],
                    m.itae_deg_s,
                    Form::Log(Tolerance::ITAE_LOG),
                    role,
                    String::new(),
                );
            } else {
                let growth = paper.itae_deg_s[i] / paper.itae_deg_s[0];
                push(
                    at("ITAE", "deg·s"),
                    paper.itae_deg_s[i],
                    paper.itae_deg_s[i],
                    m.itae_deg_s,
                    Form::GrowthFrom {
                        tol: Tolerance::ITAE_TREND_LOG,
                        sim0: itae_at_0,
                        target0: paper.itae_deg_s[0],
                    },
                    role,
                    format!(
                        "compared as its growth from 0°: paper ×{growth:.2}, sim ×{:.2}",
                        m.itae_deg_s / itae_at_0
                    ),
                );
            }

            let (joule_target, joule_unit) = match readings.joule {
                JouleReading::MilliampSquaredSeconds => (paper.joule_ma2s[i], "mA²·s"),
                JouleReading::AmpSquaredMilliseconds => (
                    paper.joule_ma2s[i] * 1e3,
                    "mA²·s; the paper's value read as A²·ms",
                ),
            };
            push(
                at("Joule", joule_unit),
                paper.joule_ma2s[i],
                joule_target,
                m.joule_ma2s,
                Form::Log(Tolerance::JOULE_LOG),
                role,
                String::new(),
            );

            if ctrl == ControllerKind::Twisting {
                push(
                    format!("super-twisting σ (22) at φ = {phi}° (deg/s)"),
                    PAPER_SIGMA[0][i],
                    PAPER_SIGMA[0][i],
                    m.sigma_obs_deg_s,
                    Form::Log(Tolerance::SIGMA_LOG),
                    Role::Training,
                    String::new(),
                );
                if held_out {
                    let counts = backward_difference_noise_counts(s, PAPER_SIGMA[1][i]);
                    push(
                        format!("backward-difference σ (22) at φ = {phi}° (deg/s)"),
                        PAPER_SIGMA[1][i],
                        PAPER_SIGMA[1][i],
                        m.sigma_bd_deg_s,
                        Form::Log(Tolerance::SIGMA_LOG),
                        Role::Infeasible,
                        format!(
                            "white encoder noise gives σ = √6·n·q/h = {:.1} deg/s per count; {} deg/s needs n = {:.0} counts ({:.1}°) of noise on every sample, more than quantisation or an encoder that works can give",
                            backward_difference_sigma_per_count(s),
                            PAPER_SIGMA[1][i],
                            counts,
                            counts * 360.0 / s.cpr.max(1.0)
                        ),
                    );
                }
            }
        }
    }

    if readings.trend_rows {
        for row in trend_rows(&cells) {
            push(
                row.what.into(),
                row.threshold,
                row.threshold,
                row.sim,
                Form::Band(row.lo, row.hi, row.tol),
                Role::Training,
                "a comparison the paper states (Sec. V-C, VI): zero inside its band".into(),
            );
        }
    }

    // Fig. 6, as Sec. V-B states it.
    for phi in PAPER_PHIS_DEG {
        let at10 = amplitude_ratio_pct(s, phi, 10.0);
        if phi == 360.0 {
            push(
                "Fig. 6 θs/θm at 10 Hz, φ = 360° (%)".into(),
                108.0,
                108.0,
                at10,
                Form::Linear(Tolerance::RATIO_PCT),
                Role::Training,
                "the maximum, +8 % (Sec. V-B)".into(),
            );
        } else {
            push(
                format!("Fig. 6 θs/θm at 10 Hz, φ = {phi}° (%)"),
                106.0,
                103.0,
                at10,
                Form::Band(100.0, 106.0, Tolerance::RATIO_PCT),
                Role::Training,
                "above 100 % beyond 5 Hz, within ±6 % (Sec. V-B): the band 100–106 %".into(),
            );
        }
        let at2 = amplitude_ratio_pct(s, phi, 2.0);
        push(
            format!("Fig. 6 θs/θm at 2 Hz, φ = {phi}° (%)"),
            103.5,
            100.0,
            at2,
            Form::Band(96.5, 103.5, Tolerance::RATIO_PCT),
            Role::Training,
            "within ±3.5 % below 2 Hz (Sec. V-B): the band 96.5–103.5 %".into(),
        );
    }

    if held_out {
        for (phi, load, paper) in FIG11_PAPER {
            let f = fig11_scenario(s, phi, load);
            let m = Metrics::of(&run(&f), &f);
            push(
                format!("Fig. 11 mean |error| at φ = {phi}°, {load} kg (deg)"),
                paper,
                paper,
                m.mae_deg.unwrap_or(f64::NAN),
                Form::Log(Tolerance::MAE_LOG),
                Role::HeldOut,
                String::new(),
            );
        }
        // Fig. 2: the paper's disturbance with F0 = 1 N against the
        // calibrated plant's static friction over the same inertia.
        for phi in [90.0, 180.0, 360.0] {
            let mut p = PlantParams::from_scenario(s);
            p.phi_rad = deg_to_rad(phi);
            let i_phi = p.effective_inertia();
            let paper = crate::plant::friction::disturbance_w(1.0, p.mu, p.phi_rad, p.rm_m, i_phi);
            let sim = p.static_coulomb_nm() / i_phi;
            push(
                format!("Fig. 2 |w| at φ = {phi}°, μ = {} (rad/s²)", p.mu),
                paper,
                paper,
                sim,
                Form::Log(1.0),
                Role::HeldOut,
                "the paper's curve is drawn with F0 = 1 N; the model's is its Coulomb friction at rest over I".into(),
            );
        }
    }
    out
}

/// One of the paper's stated comparisons as a row of the objective.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrendRow {
    /// What it compares, with its threshold.
    pub what: &'static str,
    /// The paper's threshold, in the row's terms.
    pub threshold: f64,
    /// The simulated value.
    pub sim: f64,
    /// The band the comparison holds in.
    pub lo: f64,
    /// The band's upper edge.
    pub hi: f64,
    /// The distance past the band that counts as one unit.
    pub tol: f64,
}

/// The paper's stated comparisons between trained cells (twisting and PID,
/// `cells[0]` and `cells[1]`, at 0, 90, 180 and 360°), with the thresholds
/// of [`table1`]'s trends: each row is zero while its comparison holds, so
/// it only weighs where the cells' own rows leave a comparison false.
pub fn trend_rows(cells: &[[Option<Metrics>; 4]; 2]) -> Vec<TrendRow> {
    let get = |c: usize, i: usize, f: fn(&Metrics) -> Option<f64>| {
        cells[c][i].as_ref().and_then(f).unwrap_or(f64::NAN)
    };
    let itae = |c, i| get(c, i, |m| Some(m.itae_deg_s));
    let sse = |c, i| libm::fabs(get(c, i, |m| m.sse_deg));
    let rise = |c, i| get(c, i, |m| m.rise_time_s);
    let os = |i| get(0, i, |m| m.overshoot_deg);
    let ln = libm::log;
    let inf = f64::INFINITY;
    let row = |what, threshold, sim, lo, hi, tol| TrendRow {
        what,
        threshold,
        sim,
        lo,
        hi,
        tol,
    };
    let (t, r) = (Tolerance::TREND_LOG, Tolerance::RISE_LOG);
    let mut out = Vec::new();
    for (i, what) in [
        "trend: twisting |sse| at 0° under 0.24° (deg)",
        "trend: twisting |sse| at 90° under 0.24° (deg)",
        "trend: twisting |sse| at 180° under 0.24° (deg)",
        "trend: twisting |sse| at 360° under 0.24° (deg)",
    ]
    .into_iter()
    .enumerate()
    {
        let max = threshold::TW_SSE_DEG;
        out.push(row(what, max, sse(0, i), -inf, max, Tolerance::SSE_DEG));
    }
    let growth = |a: f64, b: f64| ln(a.max(1e-9) / b.max(1e-9));
    out.push(row(
        "trend: ln of PID |sse| at 360° over 0°, at least ln 3",
        ln(threshold::PID_GROWTH),
        growth(sse(1, 3), sse(1, 0)),
        ln(threshold::PID_GROWTH),
        inf,
        t,
    ));
    out.push(row(
        "trend: ln of PID ITAE at 360° over 0°, at least ln 3",
        ln(threshold::PID_GROWTH),
        growth(itae(1, 3), itae(1, 0)),
        ln(threshold::PID_GROWTH),
        inf,
        t,
    ));
    for (i, what, hi) in [
        (
            1,
            "trend: ln of twisting over PID ITAE at 90°, below 0",
            0.0,
        ),
        (
            2,
            "trend: ln of twisting over PID ITAE at 180°, below ln 0.46",
            ln(threshold::TW_OVER_PID_ITAE),
        ),
        (
            3,
            "trend: ln of twisting over PID ITAE at 360°, below ln 0.46",
            ln(threshold::TW_OVER_PID_ITAE),
        ),
    ] {
        out.push(row(what, hi, growth(itae(0, i), itae(1, i)), -inf, hi, t));
    }
    out.push(row(
        "trend: ln of PID over twisting ITAE at 0°, below 0",
        0.0,
        growth(itae(1, 0), itae(0, 0)),
        -inf,
        0.0,
        t,
    ));
    for (i, what) in [
        (1, "trend: ln of twisting ITAE at 90° over 0°, below 0"),
        (2, "trend: ln of twisting ITAE at 180° over 0°, below 0"),
        (3, "trend: ln of twisting ITAE at 360° over 0°, below 0"),
    ] {
        out.push(row(what, 0.0, growth(itae(0, i), itae(0, 0)), -inf, 0.0, t));
    }
    for (i, what) in [
        (
            1,
            "trend: twisting overshoot at 90° less that at 0°, below 0 (deg)",
        ),
        (
            2,
            "trend: twisting overshoot at 180° less that at 90°, below 0 (deg)",
        ),
        (
            3,
            "trend: twisting overshoot at 360° less that at 180°, below 0 (deg)",
        ),
    ] {
        out.push(row(
            what,
            0.0,
            os(i) - os(i - 1),
            -inf,
            0.0,
            Tolerance::OVERSHOOT_DEG,
        ));
    }
    out.push(row(
        "trend: ln of twisting rise at 360° over 0°, at least ln 1.1",
        ln(threshold::TW_RISE_GROWTH),
        growth(rise(0, 3), rise(0, 0)),
        ln(threshold::TW_RISE_GROWTH),
        inf,
        r,
    ));
    for (i, what) in [
        (0, "trend: ln of PID over twisting rise at 0°, below 0"),
        (1, "trend: ln of PID over twisting rise at 90°, below 0"),
        (2, "trend: ln of PID over twisting rise at 180°, below 0"),
        (3, "trend: ln of PID over twisting rise at 360°, below 0"),
    ] {
        out.push(row(what, 0.0, growth(rise(1, i), rise(0, i)), -inf, 0.0, r));
    }
    out
}

/// σ (22) of the backward difference per count of white encoder noise:
/// Δv = (n_k − 2 n_{k−1} + n_{k−2}) q / h has σ = √6 q / h.
fn backward_difference_sigma_per_count(s: &Scenario) -> f64 {
    let q_deg = 360.0 / if s.cpr > 0.0 { s.cpr } else { 8192.0 };
    crate::math::sqrt(6.0) * q_deg / s.h_secs()
}

fn backward_difference_noise_counts(s: &Scenario, sigma_deg_s: f64) -> f64 {
    sigma_deg_s / backward_difference_sigma_per_count(s)
}

/// Why a calibration could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum CalibrationError {
    /// A key to fit is not a parameter, or not a number.
    UnknownKey {
        /// The key as given.
        key: String,
    },
    /// A key is listed twice.
    DuplicateKey {
        /// The key.
        key: String,
    },
    /// A bound lies outside the parameter's own range.
    OutsideRange {
        /// The key.
        key: String,
        /// The bounds given.
        lo: f64,
        /// The bounds given.
        hi: f64,
        /// The parameter's range.
        min: f64,
        /// The parameter's range.
        max: f64,
    },
    /// The identifier refused the problem.
    Fit(FitError),
}

impl fmt::Display for CalibrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownKey { key } => write!(
                f,
                "`{}` is not a numeric parameter to fit; allowed: numeric keys of docs/LINKS.md",
                Shown(key)
            ),
            Self::DuplicateKey { key } => {
                write!(
                    f,
                    "`{}` is listed twice; allowed: each key once",
                    Shown(key)
                )
            }
            Self::OutsideRange {
                key,
                lo,
                hi,
                min,
                max,
            } => write!(
                f,
                "`{}`: the bounds {lo}:{hi} are outside its range; allowed: within {min} to {max}",
                Shown(key)
            ),
            Self::Fit(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for CalibrationError {}

/// What a calibration fits, from where, and how hard.
#[derive(Clone, Debug, PartialEq)]
pub struct CalibrationOptions {
    /// The parameters to fit, with their bounds.
    pub fit: Vec<Bounded>,
    /// The readings of the paper's units.
    pub readings: Readings,
    /// Points of a Halton sequence over the bounds at which the cost is
    /// evaluated before any descent, beside the base scenario's own values.
    /// The cost is rugged (friction sticks and slips, the explicit observer
    /// chatters), so a descent alone ends in the nearest dent. Usually 1000.
    pub samples: usize,
    /// How many of the best points the solver then descends from. Usually 2.
    pub descents: usize,
    /// The solver's options.
    pub solver: FitOptions,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            fit: default_fit(),
            readings: Readings::default(),
            samples: 1000,
            descents: 2,
            solver: FitOptions {
                // A step of 10 % in the logistic coordinate: wide enough to
                // see past a single stick-slip event, narrow enough to follow
                // the trend.
                fd_step: 0.1,
                patience: 6,
                tol: 1e-10,
            },
        }
    }
}

/// A calibration's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// The fitted values, by key, in the order fitted, rounded to
    /// [`SIGNIFICANT_DIGITS`]: the precision the data support, and short
    /// enough to be defaults.
    pub params: Vec<(String, f64)>,
    /// The solver's best fit, before rounding.
    pub fit: Fit,
    /// The base scenario with the fitted values.
    pub scenario: Scenario,
    /// The training cost ½Σr² at the rounded values.
    pub cost: f64,
    /// Every observation at the rounded values.
    pub observations: Vec<Observation>,
    /// Table I's trends at the rounded values.
    pub trends: Vec<Trend>,
}

/// The significant digits a fitted value keeps.
pub const SIGNIFICANT_DIGITS: usize = 4;

impl Calibration {
    /// A 64-bit FNV-1a digest of the solver's values and residuals, the
    /// rounded values and every observation's simulated value, in hex: equal
    /// digests are equal calibrations, bit for bit.
    pub fn digest_hex(&self) -> String {
        let mut d = crate::digest::Fnv1a::new();
        d.write_f64s(&self.fit.values);
        d.write_f64s(&self.fit.residuals);
        for (_, v) in &self.params {
            d.write_f64s(&[*v]);
        }
        for o in &self.observations {
            d.write_f64s(&[o.sim, o.residual]);
        }
        format!("{:016x}", d.finish())
    }
}

/// `v` to [`SIGNIFICANT_DIGITS`] significant digits, within `[lo, hi]`.
/// Rust's float formatting is exact and the same on every platform.
fn round_significant(v: f64, lo: f64, hi: f64) -> f64 {
    let text = format!("{:.*e}", SIGNIFICANT_DIGITS - 1, v);
    text.parse::<f64>().unwrap_or(v).clamp(lo, hi)
}

/// Checks `fit` against the parameter table: known numeric keys, each once,
/// bounds within the key's range.
pub fn check_fit(fit: &[Bounded]) -> Result<(), CalibrationError> {
    if fit.is_empty() {
        return Err(CalibrationError::Fit(FitError::NoParameters));
    }
    for (i, b) in fit.iter().enumerate() {
        b.validate().map_err(CalibrationError::Fit)?;
        let Some(spec) = ParamSpec::find(&b.key) else {
            return Err(CalibrationError::UnknownKey { key: b.key.clone() });
        };
        let ParamKind::Number { min, max, .. } = spec.kind else {
            return Err(CalibrationError::UnknownKey { key: b.key.clone() });
        };
        if fit[..i].iter().any(|o| o.key == b.key) {
            return Err(CalibrationError::DuplicateKey { key: b.key.clone() });
        }
        if b.lo < min || b.hi > max {
            return Err(CalibrationError::OutsideRange {
                key: b.key.clone(),
                lo: b.lo,
                hi: b.hi,
                min,
                max,
            });
        }
    }
    Ok(())
}

fn with_values(base: &Scenario, fit: &[Bounded], values: &[f64]) -> Scenario {
    let mut s = base.clone();
    for (b, v) in fit.iter().zip(values) {
        // Within the key's range by `check_fit` and the identifier's bounds;
        // a whole-number key takes the nearest whole number.
        let v = match ParamSpec::find(&b.key).map(|p| p.kind) {
            Some(ParamKind::Number { integer: true, .. }) => libm::round(*v),
            _ => *v,
        };
        s.set(&b.key, &format!("{v}")).ok();
    }
    s
}

/// A point of the unit cube for start `k` (Halton, bases 2, 3, 5, …): spread
/// out and the same everywhere.
fn halton(k: usize, dim: usize) -> f64 {
    const PRIMES: [usize; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];
    let base = PRIMES[dim % PRIMES.len()];
    let (mut f, mut r, mut i) = (1.0, 0.0, k);
    while i > 0 {
        f /= base as f64;
        r += f * (i % base) as f64;
        i /= base;
    }
    r
}

/// The starting point `k` of a calibration: 0 is the base scenario's values
/// (kept 2 % of the range inside the bounds: on a bound the logistic is flat
/// and the parameter would never move), and k ≥ 1 the k-th Halton point of
/// the bounds, away from their edges.
fn start_point(base: &Scenario, fit: &[Bounded], k: usize) -> Vec<f64> {
    fit.iter()
        .enumerate()
        .map(|(d, b)| {
            if k == 0 {
                let margin = 0.02 * (b.hi - b.lo);
                return base
                    .number(&b.key)
                    .unwrap_or(b.lo)
                    .clamp(b.lo + margin, b.hi - margin);
            }
            let u = 0.02 + 0.96 * halton(k, d);
            match b.scale {
                Scale::Linear => b.lo + u * (b.hi - b.lo),
                Scale::Log => libm::exp(libm::log(b.lo) + u * (libm::log(b.hi) - libm::log(b.lo))),
            }
        })
        .collect()
}

fn cost(r: &[f64]) -> f64 {
    let c = 0.5 * r.iter().map(|x| x * x).sum::<f64>();
    if c.is_finite() {
        c
    } else {
        f64::INFINITY
    }
}

/// The training cost at each start point `k` of `ks` (0 is the base
/// scenario's values, k ≥ 1 the k-th Halton point): the search before the
/// descents, which a page splits among its workers. Non-finite costs are
/// infinite.
pub fn search_costs(
    base: &Scenario,
    options: &CalibrationOptions,
    ks: core::ops::Range<usize>,
) -> Vec<f64> {
    let readings = options.readings;
    ks.map(|k| {
        let values = start_point(base, &options.fit, k);
        cost(&training_residuals(
            &with_values(base, &options.fit, &values),
            readings,
        ))
    })
    .collect()
}

/// The start points the solver descends from: the `options.descents` (at
/// least one) of lowest cost among `costs` (`costs[k]` at start point `k`,
/// all `options.samples + 1` of them), the first of equals first.
pub fn best_starts(costs: &[f64], options: &CalibrationOptions) -> Vec<usize> {
    let mut ranked: Vec<(f64, usize)> = costs.iter().copied().zip(0..).collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    ranked
        .iter()
        .take(options.descents.max(1))
        .map(|&(_, k)| k)
        .collect()
}

/// Levenberg–Marquardt from start point `k`: one descent, independent of
/// the others.
pub fn descend(
    base: &Scenario,
    options: &CalibrationOptions,
    k: usize,
) -> Result<Fit, CalibrationError> {
    check_fit(&options.fit)?;
    let readings = options.readings;
    let residuals =
        |values: &[f64]| training_residuals(&with_values(base, &options.fit, values), readings);
    let start = start_point(base, &options.fit, k);
    fit(&options.fit, &start, options.solver, residuals).map_err(CalibrationError::Fit)
}

/// The calibration from its descents, in the order of [`best_starts`]: the
/// lowest cost wins (the first of equals), rounded to
/// [`SIGNIFICANT_DIGITS`], with every observation and Table I's trends at
/// the rounded values.
pub fn finish(
    base: &Scenario,
    options: &CalibrationOptions,
    fits: Vec<Fit>,
) -> Result<Calibration, CalibrationError> {
    check_fit(&options.fit)?;
    let readings = options.readings;
    let mut best: Option<Fit> = None;
    for f in fits {
        if best.as_ref().is_none_or(|b| f.cost < b.cost) {
            best = Some(f);
        }
    }
    let fit = best.ok_or(CalibrationError::Fit(FitError::NoParameters))?;
    if fit.values.len() != options.fit.len() {
        return Err(CalibrationError::Fit(FitError::StartLength {
            params: options.fit.len(),
            start: fit.values.len(),
        }));
    }
    let rounded: Vec<f64> = options
        .fit
        .iter()
        .zip(&fit.values)
        .map(|(b, v)| round_significant(*v, b.lo, b.hi))
        .collect();
    let scenario = with_values(base, &options.fit, &rounded);
    let params = options
        .fit
        .iter()
        .map(|b| (b.key.clone(), scenario.number(&b.key).unwrap_or(f64::NAN)))
        .collect();
    Ok(Calibration {
        params,
        cost: cost(&training_residuals(&scenario, readings)),
        observations: observations(&scenario, readings),
        trends: table1::table1(&scenario).trends,
        fit,
        scenario,
    })
}

/// Fits `options.fit` to the training observations on top of `base`.
///
/// The cost is evaluated at the base's values and at `options.samples`
/// Halton points over the bounds ([`search_costs`]); Levenberg–Marquardt
/// then descends from the `options.descents` best of them ([`best_starts`],
/// [`descend`]), and the lowest cost wins ([`finish`]). Deterministic: the
/// same base and options give the same bits everywhere, and the same when
/// the stages run apart, in any order, as a page's workers run them.
pub fn calibrate(
    base: &Scenario,
    options: &CalibrationOptions,
) -> Result<Calibration, CalibrationError> {
    check_fit(&options.fit)?;
    let costs = search_costs(base, options, 0..options.samples + 1);
    let fits = best_starts(&costs, options)
        .into_iter()
        .map(|k| descend(base, options, k))
        .collect::<Result<Vec<_>, _>>()?;
    finish(base, options, fits)
}

/// A number for JSON: itself, or null when it is not finite (as the CLI's
/// JSON and the page's show a missing value).
#[cfg(feature = "serde")]
pub(crate) fn finite_json(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::Value::Null
    }
}

/// The calibration as JSON: `params`, `training`, `held_out`, `infeasible`,
/// `trends`, and the fit's cost, digest and link. What `bowden calibrate
/// --format json` prints and the page shows; a non-finite number is null.
#[cfg(feature = "serde")]
pub fn to_json(c: &Calibration) -> serde_json::Value {
    let finite = finite_json;
    let group = |role| {
        c.observations
            .iter()
            .filter(|o| o.role == role)
            .map(|o| {
                serde_json::json!({
                    "what": o.what,
                    "paper": o.paper,
                    "target": o.target,
                    "sim": finite(o.sim),
                    "residual": finite(o.residual),
                    "note": o.note,
                })
            })
            .collect::<Vec<_>>()
    };
    let params: serde_json::Map<String, serde_json::Value> = c
        .params
        .iter()
        .map(|(k, v)| (k.clone(), serde_json::json!(v)))
        .collect();
    serde_json::json!({
        "params": params,
        "training": group(Role::Training),
        "held_out": group(Role::HeldOut),
        "infeasible": group(Role::Infeasible),
        "trends": c.trends,
        "cost": c.cost,
        "solver_cost": c.fit.cost,
        "start_cost": c.fit.start_cost,
        "evaluations": c.fit.evaluations,
        "termination": c.fit.termination,
        "at_bound": c.params.iter().zip(&c.fit.at_bound).filter(|(_, b)| **b).map(|((k, _), _)| k).collect::<Vec<_>>(),
        "digest": c.digest_hex(),
        "link": crate::link::encode(&c.scenario),
    })
}
