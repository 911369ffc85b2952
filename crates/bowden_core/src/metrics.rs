//! Performance indices of Sec. IV and Table I, on sampled signals.
//!
//! Each function works on plain slices in any consistent unit; [`Metrics`]
//! applies them to a [`Trajectory`] and reports in the paper's units
//! (degrees, seconds).

use alloc::vec::Vec;

use crate::math::rad_to_deg;
use crate::scenario::{ExperimentKind, Scenario};
use crate::trajectory::Trajectory;

/// ITAE (20): `∫ t·|e(t)| dt`, by the trapezoidal rule over the samples.
///
/// ```
/// use bowden_core::metrics::itae;
/// // |e| = 1 on [0, 2]: ∫ t dt = 2.
/// let t = [0.0, 0.5, 1.0, 1.5, 2.0];
/// assert_eq!(itae(&t, &[1.0; 5]), 2.0);
/// ```
pub fn itae(t: &[f64], err: &[f64]) -> f64 {
    let n = t.len().min(err.len());
    (1..n)
        .map(|i| {
            let dt = t[i] - t[i - 1];
            0.5 * dt * (t[i] * libm::fabs(err[i]) + t[i - 1] * libm::fabs(err[i - 1]))
        })
        .sum()
}

/// Overshoot past `target` in the direction of travel from `start`; zero if
/// the response never passes the target.
pub fn overshoot(y: &[f64], start: f64, target: f64) -> f64 {
    let dir = if target >= start { 1.0 } else { -1.0 };
    y.iter().map(|v| (v - target) * dir).fold(0.0, f64::max)
}

/// 10–90 % rise time, with linear interpolation between samples. `None` if
/// the response never reaches 90 % of the step, or the step is zero.
pub fn rise_time(t: &[f64], y: &[f64], start: f64, target: f64) -> Option<f64> {
    let span = target - start;
    if span == 0.0 {
        return None;
    }
    let t10 = crossing(t, y, start + 0.1 * span, span)?;
    let t90 = crossing(t, y, start + 0.9 * span, span)?;
    Some(t90 - t10)
}

/// The first time `y` reaches `level` moving in the direction of `span`.
fn crossing(t: &[f64], y: &[f64], level: f64, span: f64) -> Option<f64> {
    let dir = if span > 0.0 { 1.0 } else { -1.0 };
    let n = t.len().min(y.len());
    if n > 0 && (y[0] - level) * dir >= 0.0 {
        return Some(t[0]);
    }
    (1..n).find_map(|i| {
        let (a, b) = ((y[i - 1] - level) * dir, (y[i] - level) * dir);
        (a < 0.0 && b >= 0.0).then(|| t[i - 1] + (t[i] - t[i - 1]) * (-a / (b - a)))
    })
}

/// Steady-state error: the mean of `y − r` over the last `tail_fraction` of
/// the samples (at least one), so that one noisy sample does not decide it.
pub fn steady_state_error(y: &[f64], r: &[f64], tail_fraction: f64) -> f64 {
    let n = y.len().min(r.len());
    if n == 0 {
        return 0.0;
    }
    let tail = ((n as f64 * tail_fraction) as usize).clamp(1, n);
    let sum: f64 = (n - tail..n).map(|i| y[i] - r[i]).sum();
    sum / tail as f64
}

/// σ (22): the population standard deviation of the sample-to-sample change
/// of a velocity signal, `Δx̂2(i) = x̂2(i) − x̂2(i−1)`, i = 1..n.
///
/// ```
/// use bowden_core::metrics::sigma_of_increments;
/// // A constant slope has constant increments: σ = 0.
/// assert_eq!(sigma_of_increments(&[0.0, 1.0, 2.0, 3.0]), 0.0);
/// // Increments +1, −1, +1, −1: mean 0, σ = 1.
/// assert_eq!(sigma_of_increments(&[0.0, 1.0, 0.0, 1.0, 0.0]), 1.0);
/// ```
pub fn sigma_of_increments(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let n = (v.len() - 1) as f64;
    let mean = (v[v.len() - 1] - v[0]) / n;
    let var = v
        .windows(2)
        .map(|w| (w[1] - w[0] - mean) * (w[1] - w[0] - mean))
        .sum::<f64>()
        / n;
    crate::math::sqrt(var)
}

/// The Joule index (21), `∫ i² dt`, for a current held over each period
/// (zero-order hold): `Σ i_k² (t_{k+1} − t_k)`.
pub fn joule(t: &[f64], current: &[f64]) -> f64 {
    let n = t.len().min(current.len());
    (1..n)
        .map(|k| current[k - 1] * current[k - 1] * (t[k] - t[k - 1]))
        .sum()
}

/// Mean absolute error over the samples with `t ≥ t_from`.
pub fn mean_abs_error(t: &[f64], y: &[f64], r: &[f64], t_from: f64) -> Option<f64> {
    let (sum, count) = t
        .iter()
        .zip(y.iter().zip(r))
        .filter(|(t, _)| **t >= t_from)
        .fold((0.0, 0usize), |(s, c), (_, (y, r))| {
            (s + libm::fabs(y - r), c + 1)
        });
    (count > 0).then(|| sum / count as f64)
}

/// The largest lag between the reference's and the response's zero
/// crossings (either direction) after `t_from`, in s. Each reference
/// crossing is paired with the response's nearest crossing in the same
/// direction, before or after it: a response that leads by a millisecond
/// has a delay of −1 ms, not of a whole period. A lag is therefore measured
/// up to half a period. Only reference crossings after `t_from` count.
/// `None` if there is no pair.
pub fn max_delay(t: &[f64], y: &[f64], r: &[f64], t_from: f64) -> Option<f64> {
    let ref_crossings = crossings(t, r, t_from);
    // The response's from the start: its crossing just before `t_from` may
    // be the one nearest the reference's first.
    let out_crossings = crossings(t, y, f64::NEG_INFINITY);
    let mut worst: Option<f64> = None;
    for (tr, up) in ref_crossings {
        let nearest = out_crossings
            .iter()
            .filter(|(_, u)| *u == up)
            .map(|(ty, _)| ty - tr)
            .min_by(|a, b| libm::fabs(*a).total_cmp(&libm::fabs(*b)));
        if let Some(lag) = nearest {
            worst = Some(worst.map_or(lag, |w: f64| w.max(lag)));
        }
    }
    worst
}

/// Zero crossings (time by linear interpolation, rising or not) after `t_from`.
fn crossings(t: &[f64], x: &[f64], t_from: f64) -> Vec<(f64, bool)> {
    let n = t.len().min(x.len());
    (1..n)
        .filter(|&i| t[i - 1] >= t_from)
        .filter_map(|i| {
            let (a, b) = (x[i - 1], x[i]);
            let rising = a < 0.0 && b >= 0.0;
            let falling = a > 0.0 && b <= 0.0;
            (rising || falling).then(|| (t[i - 1] + (t[i] - t[i - 1]) * a / (a - b), rising))
        })
        .collect()
}

/// The metrics of one run, in the paper's units. Step-only and sine-only
/// entries are `None` for other experiments.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Metrics {
    /// Steady-state error θs − θd over the last 10 % of a step run, deg.
    pub sse_deg: Option<f64>,
    /// Overshoot past the step target, deg.
    pub overshoot_deg: Option<f64>,
    /// 10–90 % rise time of the step, s; `None` if 90 % is never reached.
    pub rise_time_s: Option<f64>,
    /// ITAE (20), `∫ t |θs − θd| dt`, deg·s.
    pub itae_deg_s: f64,
    /// Joule index (21), `∫ i² dt`, mA²·s.
    pub joule_ma2s: f64,
    /// σ (22) of the selected observer's velocity estimate, deg/s.
    pub sigma_obs_deg_s: f64,
    /// σ (22) of the backward-difference velocity, deg/s.
    pub sigma_bd_deg_s: f64,
    /// Mean absolute tracking error after the first period of a sine, deg.
    pub mae_deg: Option<f64>,
    /// Largest zero-crossing delay after the first period of a sine, s.
    pub max_delay_s: Option<f64>,
}

impl Metrics {
    /// The share of the run's end that [`Metrics::sse_deg`] averages over.
    pub const SSE_TAIL_FRACTION: f64 = 0.1;

    /// Every metric of a run of `scenario` recorded in `traj`.
    pub fn of(traj: &Trajectory, scenario: &Scenario) -> Self {
        let t = &traj.t_s;
        let y = &traj.theta_s_rad;
        let r = &traj.ref_rad;
        let err: Vec<f64> = y.iter().zip(r).map(|(y, r)| y - r).collect();
        let mut m = Self {
            sse_deg: None,
            overshoot_deg: None,
            rise_time_s: None,
            itae_deg_s: rad_to_deg(itae(t, &err)),
            joule_ma2s: joule(t, &traj.current_a) * 1e6,
            sigma_obs_deg_s: rad_to_deg(sigma_of_increments(&traj.vel_hat_rad_s)),
            sigma_bd_deg_s: rad_to_deg(sigma_of_increments(&traj.vel_bd_rad_s)),
            mae_deg: None,
            max_delay_s: None,
        };
        match scenario.exp {
            ExperimentKind::Step => {
                let start = y.first().copied().unwrap_or(0.0);
                let target = r.last().copied().unwrap_or(0.0);
                m.sse_deg = Some(rad_to_deg(steady_state_error(
                    y,
                    r,
                    Self::SSE_TAIL_FRACTION,
                )));
                m.overshoot_deg = Some(rad_to_deg(overshoot(y, start, target)));
                m.rise_time_s = rise_time(t, y, start, target);
            }
            ExperimentKind::Sine => {
                let first_period = 1.0 / scenario.freq_hz;
                m.mae_deg = mean_abs_error(t, y, r, first_period).map(rad_to_deg);
                m.max_delay_s = max_delay(t, y, r, first_period);
            }
            ExperimentKind::Sweep | ExperimentKind::Ident => {}
        }
        m
    }
}
