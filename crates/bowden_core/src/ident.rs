//! Identification of recorded runs: the plant's friction and inertia from
//! what a run measured (the angle) and what it commanded (the torque).
//!
//! The method is equation error on the one-mass model (9), fitted by the
//! bounded Levenberg–Marquardt of [`crate::identify`]:
//!
//! `I(μ,φ) θ̈ + (r_m/r_s) e^{μφ} τd(θ) + b(φ) θ̇ + sgn θ̇ · T(θ̇) = τ`,
//!
//! where `T` is the Stribeck level between the breakaway and the Coulomb
//! friction at rest ([`PlantParams::static_coulomb_nm`]). The angle's
//! velocity and acceleration come from a Savitzky–Golay quadratic over
//! [`WINDOW`] samples, and the torque is averaged over the periods that
//! window spans with the weights the acceleration estimate gives them, so
//! both sides of the equation see the same smoothing. Only
//! samples that move faster than [`MOVING_RAD_S`] are used: at rest the
//! friction is anything up to the breakaway, and the equation says nothing.
//!
//! Several recordings may be fitted together; each carries its own scenario
//! (its φ, its load, …). Runs at two or more bending angles separate b0 from
//! b1 and μ from F0, which one bend cannot: at one φ only the level
//! F0 (e^{μφ} − 1) r_m is seen (and μ only weakly, through the inertia (8)).
//! docs/IDENTIFY.md says what each experiment can identify.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;

use nalgebra::DMatrix;

use crate::identify::{fit, Bounded, FitError, FitOptions};
use crate::link;
use crate::math::{deg_to_rad, rad_to_deg};
use crate::params::{ParamKind, ParamSpec};
use crate::plant::friction::{effective_inertia, stribeck, stribeck_cut};
use crate::plant::PlantParams;
use crate::scenario::Scenario;
use crate::sim::run;
use crate::text::Shown;

/// Samples per Savitzky–Golay window (odd): 155 ms at h = 5 ms. Long, so
/// that a sample taken a millisecond early or late (a Linux loop's jitter,
/// which a recording stamped with nominal times does not show) averages
/// out of the acceleration.
pub const WINDOW: usize = 31;

/// The slowest motion used, rad/s (about 3°/s).
pub const MOVING_RAD_S: f64 = 0.05;

/// The fewest rows a recording must have.
pub const MIN_ROWS: usize = 50;

/// The parameters fitted when `--fit` is not given.
pub const DEFAULT_FIT: [&str; 6] = [
    "mu",
    "f0_n",
    "visc0_nms_per_rad",
    "visc1_nms_per_rad",
    "stiction_ratio",
    "im_kgm2",
];

/// The parameters that can be fitted: those the equation depends on.
pub const FITTABLE: [&str; 9] = [
    "mu",
    "f0_n",
    "visc0_nms_per_rad",
    "visc1_nms_per_rad",
    "stiction_ratio",
    "stribeck_rad_s",
    "im_kgm2",
    "coulomb0_nm",
    "pre_friction",
];

/// A recorded run: time, measured angle and commanded torque.
#[derive(Clone, Debug, PartialEq)]
pub struct RunData {
    /// Time, s, strictly increasing.
    pub t_s: Vec<f64>,
    /// The measured angle, rad.
    pub theta_rad: Vec<f64>,
    /// The commanded torque, N·m, held over each period.
    pub tau_nm: Vec<f64>,
}

/// Why recordings could not be identified. Each names the file, and the row
/// or column where it can.
#[derive(Clone, Debug, PartialEq)]
pub enum IdentError {
    /// A column the identifier needs is missing.
    MissingColumn {
        /// The file.
        file: String,
        /// What is missing: the columns that may stand for it.
        wanted: &'static str,
        /// The header as found.
        header: String,
    },
    /// Fewer rows than [`MIN_ROWS`].
    TooFewRows {
        /// The file.
        file: String,
        /// Its rows.
        rows: usize,
    },
    /// A row's time is not after the row before.
    TimeNotIncreasing {
        /// The file.
        file: String,
        /// The line, from 1.
        line: usize,
    },
    /// A value is not a finite number.
    NotANumber {
        /// The file.
        file: String,
        /// The line, from 1.
        line: usize,
        /// The column's name.
        column: String,
    },
    /// A row has fewer fields than the header.
    ShortRow {
        /// The file.
        file: String,
        /// The line, from 1.
        line: usize,
    },
    /// A `--fit` key that the equation does not depend on.
    UnknownFitKey(String),
    /// No parameter to fit.
    EmptyFit,
    /// A recording that never moves faster than [`MOVING_RAD_S`].
    NoMotion {
        /// The file.
        file: String,
    },
    /// The solver refused (a bound or a start).
    Fit(FitError),
    /// No fitted key changes the equation for these recordings.
    NothingIdentifiable(Vec<String>),
}

impl fmt::Display for IdentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IdentError::MissingColumn { file, wanted, header } => write!(
                f,
                "{}: no column {wanted}; the header is `{}`",
                Shown(file),
                Shown(header)
            ),
            IdentError::TooFewRows { file, rows } => write!(
                f,
                "{}: {rows} rows; an identification needs at least {MIN_ROWS}",
                Shown(file)
            ),
            IdentError::TimeNotIncreasing { file, line } => write!(
                f,
                "{}, line {line}: t_s is not after the line before; time must increase",
                Shown(file)
            ),
            IdentError::NotANumber { file, line, column } => write!(
                f,
                "{}, line {line}: `{}` is not a finite number",
                Shown(file),
                Shown(column)
            ),
            IdentError::ShortRow { file, line } => write!(
                f,
                "{}, line {line}: fewer values than the header has columns",
                Shown(file)
            ),
            IdentError::UnknownFitKey(key) => write!(
                f,
                "cannot fit `{}`; allowed: {}",
                Shown(key),
                FITTABLE.join(", ")
            ),
            IdentError::EmptyFit => write!(f, "--fit names no parameter; allowed: {}", FITTABLE.join(", ")),
            IdentError::NoMotion { file } => write!(
                f,
                "{}: the angle never moves faster than {:.1}°/s, so it says nothing about friction; record an exp=ident run",
                Shown(file),
                rad_to_deg(MOVING_RAD_S)
            ),
            IdentError::Fit(e) => write!(f, "{e}"),
            IdentError::NothingIdentifiable(keys) => write!(
                f,
                "these recordings say nothing of {}: none of them changes the equation; fit others or record an exp=ident run",
                keys.join(", ")
            ),
        }
    }
}

/// The index of the first of `names` in `header`.
fn column(header: &[&str], names: &[&str]) -> Option<usize> {
    names
        .iter()
        .find_map(|n| header.iter().position(|h| h == n))
}

/// Reads a recording: the CLI's `run --format csv` (`t_s`, `theta_s_deg`,
/// `tau_nm`) or the rig's (`t_s`, `theta_deg`, `tau_cmd_nm`). Lines that
/// start with `#` are comments.
///
/// A rig recording says in a first comment, `# angle_read=fresh` or
/// `# angle_read=reply`, when its angles were read. A fresh angle was read
/// at its row's own time and is read so. A reply's angle is one period old:
/// each row holds the torque its period commanded and the angle of the
/// motor's reply to the command before, which the loop computed it from.
/// So the angle of row k + 1 is the angle at row k's time, and it is read
/// so; the last row's torque, whose angle no row holds, is dropped. A rig
/// recording without the comment comes from before the rig read fresh
/// angles, and is a reply's.
///
/// ```
/// use bowden_core::ident::parse_csv;
/// let mut rig = String::from("t_s,theta_deg,tau_cmd_nm\n");
/// for k in 0..60 {
///     rig.push_str(&format!("{},{},{}\n", k as f64 * 0.005, k, 0.1));
/// }
/// let d = parse_csv("rig.csv", &rig).unwrap();
/// assert_eq!(d.t_s.len(), 59);
/// assert_eq!(d.theta_rad[0], 1f64.to_radians()); // row 1's angle, at row 0's time
/// assert_eq!(d.t_s[0], 0.0);
/// let fresh = format!("# angle_read=fresh\n{rig}");
/// let d = parse_csv("rig.csv", &fresh).unwrap();
/// assert_eq!(d.t_s.len(), 60);
/// assert_eq!(d.theta_rad[1], 1f64.to_radians()); // row 1's angle, at its time
/// ```
pub fn parse_csv(file: &str, text: &str) -> Result<RunData, IdentError> {
    let fresh = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .any(|l| l.trim() == "# angle_read=fresh");
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty());
    let Some((_, head)) = lines.next() else {
        return Err(IdentError::TooFewRows {
            file: file.into(),
            rows: 0,
        });
    };
    let header: Vec<&str> = head.split(',').map(str::trim).collect();
    let missing = |wanted| IdentError::MissingColumn {
        file: file.into(),
        wanted,
        header: head.to_string(),
    };
    let it = column(&header, &["t_s"]).ok_or_else(|| missing("t_s"))?;
    let ith = column(&header, &["theta_deg", "theta_s_deg"])
        .ok_or_else(|| missing("theta_deg or theta_s_deg"))?;
    let itau = column(&header, &["tau_cmd_nm", "tau_nm"])
        .ok_or_else(|| missing("tau_cmd_nm or tau_nm"))?;
    let rig = header[itau] == "tau_cmd_nm";
    let mut d = RunData {
        t_s: Vec::new(),
        theta_rad: Vec::new(),
        tau_nm: Vec::new(),
    };
    for (i, line) in lines {
        let n = i + 1;
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() < header.len() {
            return Err(IdentError::ShortRow {
                file: file.into(),
                line: n,
            });
        }
        let value = |k: usize| {
            fields[k]
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| IdentError::NotANumber {
                    file: file.into(),
                    line: n,
                    column: header[k].to_string(),
                })
        };
        let t = value(it)?;
        if d.t_s.last().is_some_and(|&last| t <= last) {
            return Err(IdentError::TimeNotIncreasing {
                file: file.into(),
                line: n,
            });
        }
        d.t_s.push(t);
        d.theta_rad.push(deg_to_rad(value(ith)?));
        d.tau_nm.push(value(itau)?);
    }
    if rig && !fresh && !d.t_s.is_empty() {
        d.theta_rad.remove(0);
        d.t_s.pop();
        d.tau_nm.pop();
    }
    if d.t_s.len() < MIN_ROWS {
        return Err(IdentError::TooFewRows {
            file: file.into(),
            rows: d.t_s.len(),
        });
    }
    Ok(d)
}

/// One equation row: the smoothed angle, velocity, acceleration and torque
/// at a sample.
#[derive(Clone, Copy, Debug)]
struct Row {
    theta: f64,
    v: f64,
    a: f64,
    tau: f64,
}

/// How far from even a window's sample times may be, as a share of its
/// mean period, for the even Savitzky–Golay weights: a simulated run's
/// times are even to rounding; a rig's, stamped when each period really
/// ran, are not, and get a fit at their own times.
const EVEN_WITHIN: f64 = 1e-6;

/// One window's quadratic: the angle, velocity and acceleration at its
/// centre and, for an uneven window, the weights of its periods' torques.
struct Fit {
    theta: f64,
    v: f64,
    a: f64,
    weights: Option<Vec<f64>>,
}

/// The least-squares quadratic through a window sampled at uneven times
/// `t` (angles `y`), about the centre time `t0`, and the weight of each
/// period's held torque in its acceleration: the acceleration is Σ c_i y_i,
/// and a constant acceleration a_j over the period from t_j to t_{j+1}
/// moves each later sample by a_j Δ_j (t_i − t_j − Δ_j/2), so the period's
/// weight is Σ_{i>j} c_i Δ_j (t_i − (t_j + t_{j+1})/2) (they sum to 1,
/// as the even weights do). `None` when the times cannot carry a quadratic.
fn uneven_fit(t: &[f64], y: &[f64], t0: f64) -> Option<Fit> {
    let n = t.len();
    let h = (t[n - 1] - t[0]) / (n - 1) as f64;
    // Times about the centre in periods, so the normal equations stay well
    // conditioned.
    let u: Vec<f64> = t.iter().map(|ti| (ti - t0) / h).collect();
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut b = nalgebra::Vector3::<f64>::zeros();
    for (ui, yi) in u.iter().zip(y) {
        let x = nalgebra::Vector3::new(1.0, *ui, ui * ui);
        m += x * x.transpose();
        b += x * *yi;
    }
    let inv = m.try_inverse()?;
    let c = inv * b;
    // The acceleration's coefficient of each sample: 2/h² · row 2 of
    // (XᵀX)⁻¹ times that sample's (1, u, u²).
    let row = inv.row(2);
    let per_sample: Vec<f64> = u
        .iter()
        .map(|ui| 2.0 / (h * h) * (row[0] + row[1] * ui + row[2] * ui * ui))
        .collect();
    let weights = (0..n - 1)
        .map(|j| {
            let (tj, tn) = (t[j], t[j + 1]);
            let mid = 0.5 * (tj + tn);
            (j + 1..n)
                .map(|i| per_sample[i] * (tn - tj) * (t[i] - mid))
                .sum::<f64>()
        })
        .collect();
    Some(Fit {
        theta: c[0],
        v: c[1] / h,
        a: 2.0 * c[2] / (h * h),
        weights: Some(weights),
    })
}

/// The equation rows of a recording: Savitzky–Golay over [`WINDOW`]
/// samples, the torque averaged over the periods the window spans with the
/// weights the acceleration estimate gives them, only where it moves.
fn rows_of(d: &RunData) -> Vec<Row> {
    let m = WINDOW / 2;
    let n = d.t_s.len();
    let mut out = Vec::new();
    if n < WINDOW {
        return out;
    }
    // Σ j², and Σ (j² − μ2)² for the quadratic term, j = −m..m.
    let sq = |x: f64| x * x;
    let jj: f64 = (0..WINDOW).map(|i| sq(i as f64 - m as f64)).sum();
    let mu2 = jj / WINDOW as f64;
    let qq: f64 = (0..WINDOW).map(|i| sq(sq(i as f64 - m as f64) - mu2)).sum();
    // The torque is held over each period, so the estimated acceleration
    // is a weighted mean of the periods' accelerations: for the period that
    // starts at sample j (from the centre), its weight is Σ_{i>j} c_i (i − j
    // − ½) with the quadratic's c_i = 2 (i² − μ2)/qq (and h cancels). The
    // torque is averaged with the same weights (they sum to 1), so a
    // chattering torque meets the acceleration it caused.
    let weights: Vec<f64> = (0..2 * m)
        .map(|jj_| {
            let j = jj_ as f64 - m as f64;
            (0..WINDOW)
                .map(|ii| ii as f64 - m as f64)
                .filter(|&i| i > j)
                .map(|i| 2.0 * (i * i - mu2) / qq * (i - j - 0.5))
                .sum()
        })
        .collect();
    for k in m..n - m {
        let window = &d.t_s[k - m..=k + m];
        let h = (d.t_s[k + m] - d.t_s[k - m]) / (2 * m) as f64;
        let even = window
            .iter()
            .enumerate()
            .all(|(i, t)| libm::fabs(t - (window[0] + i as f64 * h)) <= EVEN_WITHIN * h);
        let fit = if even {
            let (mut s1, mut s2, mut s0) = (0.0, 0.0, 0.0);
            for i in 0..WINDOW {
                let j = i as f64 - m as f64;
                let y = d.theta_rad[k - m + i];
                s0 += y;
                s1 += j * y;
                s2 += (j * j - mu2) * y;
            }
            let a2 = s2 / qq;
            Fit {
                theta: s0 / WINDOW as f64 - a2 * mu2,
                v: s1 / jj / h,
                a: 2.0 * a2 / (h * h),
                weights: None,
            }
        } else {
            match uneven_fit(window, &d.theta_rad[k - m..=k + m], d.t_s[k]) {
                Some(fit) => fit,
                None => continue,
            }
        };
        let v = fit.v;
        if libm::fabs(v) <= MOVING_RAD_S {
            continue;
        }
        // The friction must slide the same way over the whole window: at
        // both ends (a sixth of the window each) the joint moves the way of
        // v, at half the slowest speed used or more. A joint stuck at a
        // reversal for part of the window is not sliding there.
        let q = WINDOW / 6;
        let least = 0.5 * MOVING_RAD_S * (d.t_s[k - m + q] - d.t_s[k - m]);
        let head = d.theta_rad[k - m + q] - d.theta_rad[k - m];
        let least_tail = 0.5 * MOVING_RAD_S * (d.t_s[k + m] - d.t_s[k + m - q]);
        let tail = d.theta_rad[k + m] - d.theta_rad[k + m - q];
        let dir = crate::math::sign(v);
        if head * dir < least || tail * dir < least_tail {
            continue;
        }
        let tau = d.tau_nm[k - m..k + m]
            .iter()
            .zip(fit.weights.as_deref().unwrap_or(&weights))
            .map(|(t, w)| t * w)
            .sum::<f64>();
        out.push(Row {
            theta: fit.theta,
            v,
            a: fit.a,
            tau,
        });
    }
    out
}

/// The coefficients of the equation for one plant: what every row of a
/// recording shares, made once per evaluation, not per row.
struct Equation {
    p: PlantParams,
    inertia: f64,
    load_gain: f64,
    viscous: f64,
    coulomb: f64,
    breakaway: f64,
    per_stribeck: f64,
    cut: f64,
}

impl Equation {
    fn of(s: &Scenario) -> Self {
        let p = PlantParams::from_scenario(s);
        let coulomb = p.static_coulomb_nm();
        Self {
            inertia: effective_inertia(p.im_kgm2, p.is_kgm2, p.rm_m, p.rs_m, p.mu, p.phi_rad),
            load_gain: p.rm_m / p.rs_m * p.capstan_gain(),
            viscous: p.viscous(),
            coulomb,
            breakaway: p.stiction_ratio * coulomb,
            per_stribeck: 1.0 / p.stribeck_rad_s,
            cut: stribeck_cut(p.stiction_ratio),
            p,
        }
    }

    /// The residual of one row, N·m.
    fn residual(&self, row: &Row) -> f64 {
        let level = stribeck(
            self.coulomb,
            self.breakaway,
            self.per_stribeck,
            self.cut,
            row.v,
        );
        self.inertia * row.a
            + self.load_gain * self.p.load_torque(row.theta)
            + self.viscous * row.v
            + crate::math::sign(row.v) * level
            - row.tau
    }
}

/// The bounds of a fitted key, from the parameter table: a log scale where
/// the range spans more than two decades above zero.
fn bounds_of(key: &str) -> Result<Bounded, IdentError> {
    if !FITTABLE.contains(&key) {
        return Err(IdentError::UnknownFitKey(key.into()));
    }
    let spec = ParamSpec::find(key).ok_or_else(|| IdentError::UnknownFitKey(key.into()))?;
    let ParamKind::Number { min, max, .. } = spec.kind else {
        return Err(IdentError::UnknownFitKey(key.into()));
    };
    Ok(if min > 0.0 && max / min > 100.0 {
        Bounded::log(key, min, max)
    } else {
        Bounded::linear(key, min, max)
    })
}

/// The identified values.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Identified {
    /// The fitted values, by key, in the order asked.
    pub params: Vec<(String, f64)>,
    /// 95 % confidence intervals from the Jacobian at the optimum (normal
    /// approximation, σ² from the residuals), clipped to the bounds; the
    /// whole range where the data do not determine a parameter.
    pub ci95: Vec<(String, [f64; 2])>,
    /// The angle's RMS difference, deg, between each recording and its
    /// re-simulation with the identified values, over all recordings.
    pub residual_rms_deg: f64,
    /// The RMS of the equation residuals at the optimum, N·m.
    pub equation_rms_nm: f64,
    /// Equation rows used (samples in motion), over all recordings.
    pub rows: usize,
    /// Keys the recordings say nothing of: kept at their start, with the
    /// whole range as their interval.
    pub unidentified: Vec<String>,
    /// The first recording's scenario with the identified values: the
    /// link that re-simulates it.
    pub link: String,
}

/// Identifies `keys` from `runs`, each with the scenario it was recorded
/// under (its φ, load, controller, experiment; the start of every fitted
/// key). `names` name the runs in messages.
pub fn identify(
    runs: &[(&str, RunData, Scenario)],
    keys: &[&str],
) -> Result<Identified, IdentError> {
    if keys.is_empty() {
        return Err(IdentError::EmptyFit);
    }
    let bounds = keys
        .iter()
        .map(|k| bounds_of(k))
        .collect::<Result<Vec<_>, _>>()?;
    let mut rows = Vec::with_capacity(runs.len());
    for (name, d, _) in runs {
        let r = rows_of(d);
        if r.is_empty() {
            return Err(IdentError::NoMotion {
                file: (*name).into(),
            });
        }
        rows.push(r);
    }
    let base = &runs[0].2;
    let start: Vec<f64> = keys
        .iter()
        .zip(&bounds)
        .map(|(k, b)| {
            let v = base.number(k).unwrap_or(0.0);
            // A start on a bound is moved just inside it.
            let (lo, hi) = (b.lo, b.hi);
            v.clamp(lo + 1e-6 * (hi - lo), hi - 1e-6 * (hi - lo))
        })
        .collect();
    let with = |values: &[f64]| -> Vec<Scenario> {
        runs.iter()
            .map(|(_, _, s)| {
                let mut s = s.clone();
                for (k, v) in keys.iter().zip(values) {
                    s.apply_number(k, *v);
                }
                s
            })
            .collect()
    };
    let residuals = |values: &[f64]| -> Vec<f64> {
        let mut out = Vec::new();
        for (s, rs) in with(values).iter().zip(&rows) {
            let eq = Equation::of(s);
            // Each recording weighs the same whatever its length.
            let w = 1.0 / crate::math::sqrt(rs.len() as f64);
            out.extend(rs.iter().map(|r| w * eq.residual(r)));
        }
        out
    };
    // A parameter these data say nothing of (stiction, when no sample moves
    // slowly enough to feel its hump) would leave the solver a flat
    // direction: it keeps its start, is reported unidentified, and the
    // others are fitted without it.
    let r0 = residuals(&start);
    let moves: Vec<bool> = (0..keys.len())
        .map(|i| {
            let b = &bounds[i];
            let mut p = start.clone();
            p[i] = if start[i] + 0.01 * (b.hi - b.lo) <= b.hi {
                start[i] + 0.01 * (b.hi - b.lo)
            } else {
                start[i] - 0.01 * (b.hi - b.lo)
            };
            residuals(&p).iter().zip(&r0).any(|(a, b)| a != b)
        })
        .collect();
    let free: Vec<usize> = (0..keys.len()).filter(|&i| moves[i]).collect();
    if free.is_empty() {
        return Err(IdentError::NothingIdentifiable(
            keys.iter().map(|k| k.to_string()).collect(),
        ));
    }
    let full = |sub: &[f64]| -> Vec<f64> {
        let mut p = start.clone();
        for (&i, v) in free.iter().zip(sub) {
            p[i] = *v;
        }
        p
    };
    let sub_bounds: Vec<Bounded> = free.iter().map(|&i| bounds[i].clone()).collect();
    let sub_start: Vec<f64> = free.iter().map(|&i| start[i]).collect();
    let sub_residuals = |sub: &[f64]| residuals(&full(sub));
    let options = FitOptions {
        fd_step: 1e-6,
        patience: 200,
        tol: 1e-10,
    };
    let mut f = fit(&sub_bounds, &sub_start, options, sub_residuals).map_err(IdentError::Fit)?;
    let sub_ci = intervals(&sub_bounds, &f.values, &sub_residuals);
    let mut ci95: Vec<[f64; 2]> = bounds.iter().map(|b| [b.lo, b.hi]).collect();
    for (&i, ci) in free.iter().zip(sub_ci) {
        ci95[i] = ci;
    }
    f.values = full(&f.values);
    let unidentified: Vec<String> = (0..keys.len())
        .filter(|&i| !moves[i])
        .map(|i| keys[i].to_string())
        .collect();
    let total_rows: usize = rows.iter().map(Vec::len).sum();
    let weights: Vec<f64> = rows
        .iter()
        .map(|r| crate::math::sqrt(r.len() as f64))
        .collect();
    // The unweighted equation RMS, N·m.
    let mut sq = 0.0;
    let mut i = 0;
    for (r, w) in rows.iter().zip(&weights) {
        for _ in 0..r.len() {
            sq += (f.residuals[i] * w) * (f.residuals[i] * w);
            i += 1;
        }
    }
    let scenarios = with(&f.values);
    let mut se = 0.0;
    let mut count = 0usize;
    for ((_, d, _), s) in runs.iter().zip(&scenarios) {
        let traj = run(s);
        for (k, t) in d.t_s.iter().enumerate() {
            let j = libm::round(t / s.h_secs()) as usize;
            if let Some(y) = traj.theta_s_rad.get(j) {
                let e = rad_to_deg(y - d.theta_rad[k]);
                se += e * e;
                count += 1;
            }
        }
    }
    Ok(Identified {
        params: keys
            .iter()
            .map(|k| k.to_string())
            .zip(f.values.iter().copied())
            .collect(),
        ci95: keys.iter().map(|k| k.to_string()).zip(ci95).collect(),
        residual_rms_deg: if count > 0 {
            crate::math::sqrt(se / count as f64)
        } else {
            f64::NAN
        },
        equation_rms_nm: crate::math::sqrt(sq / total_rows as f64),
        rows: total_rows,
        unidentified,
        link: link::encode(&scenarios[0]),
    })
}

/// 95 % intervals from J at `values` (central differences in the values
/// themselves): σ² (JᵀJ)⁻¹ with σ² = Σr²/(m − n), ± 1.96 σ_i, clipped to the
/// bounds; a parameter the data do not determine gets its whole range.
fn intervals(
    bounds: &[Bounded],
    values: &[f64],
    residuals: &impl Fn(&[f64]) -> Vec<f64>,
) -> Vec<[f64; 2]> {
    let n = values.len();
    let r0 = residuals(values);
    let m = r0.len();
    let whole = || bounds.iter().map(|b| [b.lo, b.hi]).collect::<Vec<_>>();
    if m <= n {
        return whole();
    }
    let mut j = DMatrix::<f64>::zeros(m, n);
    for c in 0..n {
        let b = &bounds[c];
        let step = 1e-6 * (b.hi - b.lo);
        let mut up = values.to_vec();
        let mut down = values.to_vec();
        up[c] = (values[c] + step).min(b.hi);
        down[c] = (values[c] - step).max(b.lo);
        let (ru, rd) = (residuals(&up), residuals(&down));
        let dx = up[c] - down[c];
        for r in 0..m {
            j[(r, c)] = (ru[r] - rd[r]) / dx;
        }
    }
    let sigma2 = r0.iter().map(|r| r * r).sum::<f64>() / (m - n) as f64;
    let jtj = j.transpose() * &j;
    let Some(inv) = jtj.clone().try_inverse() else {
        return whole();
    };
    (0..n)
        .map(|i| {
            let var = sigma2 * inv[(i, i)];
            let b = &bounds[i];
            // A column the data barely touch: its variance dwarfs its range.
            if !var.is_finite() || var < 0.0 || crate::math::sqrt(var) > (b.hi - b.lo) {
                return [b.lo, b.hi];
            }
            let half = 1.96 * crate::math::sqrt(var);
            [(values[i] - half).max(b.lo), (values[i] + half).min(b.hi)]
        })
        .collect()
}

/// What `bowden identify --format json` prints and the page shows:
/// `{params: {key: value}, ci95: {key: [lo, hi]}, residual_rms_deg,
/// equation_rms_nm, rows, unidentified, link}`; a non-finite number is null.
#[cfg(feature = "serde")]
pub fn to_json(id: &Identified) -> serde_json::Value {
    let finite = crate::calibrate::finite_json;
    let params: serde_json::Map<String, serde_json::Value> = id
        .params
        .iter()
        .map(|(k, v)| (k.clone(), finite(*v)))
        .collect();
    let ci95: serde_json::Map<String, serde_json::Value> = id
        .ci95
        .iter()
        .map(|(k, [lo, hi])| (k.clone(), serde_json::json!([finite(*lo), finite(*hi)])))
        .collect();
    serde_json::json!({
        "params": params,
        "ci95": ci95,
        "residual_rms_deg": finite(id.residual_rms_deg),
        "equation_rms_nm": finite(id.equation_rms_nm),
        "rows": id.rows,
        "unidentified": id.unidentified,
        "link": id.link,
    })
}

/// The link a recording says it was made with: the `--link` of the first
/// line `bowden run --format csv` writes (`# bowden run --link '…'`), if
/// there is one.
pub fn link_in_csv(text: &str) -> Option<&str> {
    let first = text.lines().next()?;
    let rest = first.strip_prefix("# bowden run --link '")?;
    rest.split_once('\'').map(|(link, _)| link)
}

/// The link a recording is identified on when none is given with it: the
/// one its first line names ([`link_in_csv`]), else the empty link, which
/// is today's defaults. The CLI and the page both read a recording so.
///
/// ```
/// use bowden_core::ident::recorded_link;
/// assert_eq!(recorded_link("# bowden run --link 'v=3&phi_deg=90' --format csv\nt_s\n"), "v=3&phi_deg=90");
/// assert_eq!(recorded_link("t_s,theta_deg\n0,0\n"), "");
/// ```
pub fn recorded_link(text: &str) -> &str {
    link_in_csv(text).unwrap_or("")
}

/// The scenario of a recording's `#link` (strict), for messages that name
/// the file.
pub fn scenario_of(file: &str, link_text: &str) -> Result<Scenario, String> {
    link::decode(link_text).map_err(|e| format!("{}: {e}", Shown(file)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    /// Uneven times about 5 ms apart, as a rig stamps them.
    fn uneven_times(n: usize) -> Vec<f64> {
        let mut t = 0.0;
        (0..n)
            .map(|i| {
                let now = t;
                // A deterministic jitter of up to ±1.5 ms.
                t += 0.005 + 0.0015 * libm::sin(i as f64 * 2.3);
                now
            })
            .collect()
    }

    #[test]
    fn an_uneven_window_recovers_a_quadratics_velocity_and_acceleration() {
        let t = uneven_times(WINDOW);
        let t0 = t[WINDOW / 2];
        let (p, v, a) = (0.3, -1.7, 12.0);
        let y: Vec<f64> = t
            .iter()
            .map(|ti| p + v * (ti - t0) + 0.5 * a * (ti - t0) * (ti - t0))
            .collect();
        let fit = uneven_fit(&t, &y, t0).unwrap();
        assert!((fit.theta - p).abs() < 1e-12, "{}", fit.theta);
        assert!((fit.v - v).abs() < 1e-9, "{}", fit.v);
        assert!((fit.a - a).abs() < 1e-7, "{}", fit.a);
    }

    #[test]
    fn an_uneven_windows_torque_weights_are_what_each_held_period_adds_to_the_acceleration() {
        // Piecewise-constant accelerations over the periods: the fitted
        // acceleration is the weighted mean of the periods' own.
        let t = uneven_times(WINDOW);
        let acc: Vec<f64> = (0..WINDOW - 1)
            .map(|j| libm::cos(j as f64 * 0.7) * 20.0)
            .collect();
        let (mut y, mut vel) = (vec![0.0; WINDOW], 0.0);
        for j in 0..WINDOW - 1 {
            let dt = t[j + 1] - t[j];
            y[j + 1] = y[j] + vel * dt + 0.5 * acc[j] * dt * dt;
            vel += acc[j] * dt;
        }
        let fit = uneven_fit(&t, &y, t[WINDOW / 2]).unwrap();
        let weights = fit.weights.unwrap();
        assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        let mean: f64 = weights.iter().zip(&acc).map(|(w, a)| w * a).sum();
        assert!(
            (mean - fit.a).abs() < 1e-6 * fit.a.abs().max(1.0),
            "{mean} against {}",
            fit.a
        );
    }

    #[test]
    fn even_times_keep_the_even_savitzky_golay_weights() {
        // The even weights and the uneven fit agree on even times.
        let t: Vec<f64> = (0..WINDOW).map(|i| i as f64 * 0.005).collect();
        let y: Vec<f64> = t.iter().map(|ti| libm::sin(3.0 * ti)).collect();
        let fit = uneven_fit(&t, &y, t[WINDOW / 2]).unwrap();
        let m = WINDOW / 2;
        let jj: f64 = (0..WINDOW).map(|i| (i as f64 - m as f64).powi(2)).sum();
        let s1: f64 = (0..WINDOW).map(|i| (i as f64 - m as f64) * y[i]).sum();
        assert!((fit.v - s1 / jj / 0.005).abs() < 1e-9);
    }
}
