//! Performance indices of Sec. IV and Table I, on sampled signals.
//!
//! Each function works on plain slices in any consistent unit; [`Metrics`]
//! applies them to a [`Trajectory`] and reports in the paper's units
//! (degrees, seconds).

use alloc::vec::Vec;

use crate::math::rad_to_deg;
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

/// The Table-I metrics of one step run, in the paper's units.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Metrics {
    /// ITAE (20), deg·s.
    pub itae_deg_s: f64,
    /// Overshoot past the step target, deg.
    pub overshoot_deg: f64,
    /// 10–90 % rise time, s; `None` if 90 % is never reached.
    pub rise_time_s: Option<f64>,
    /// Steady-state error θ − θd over the last 10 % of the run, deg.
    pub sse_deg: f64,
}

impl Metrics {
    /// The share of the run's end that [`Metrics::sse_deg`] averages over.
    pub const SSE_TAIL_FRACTION: f64 = 0.1;

    /// The metrics of a step response recorded in `traj`.
    pub fn of_step(traj: &Trajectory) -> Self {
        let start = traj.theta_rad.first().copied().unwrap_or(0.0);
        let target = traj.ref_rad.last().copied().unwrap_or(0.0);
        let err: Vec<f64> = traj
            .theta_rad
            .iter()
            .zip(&traj.ref_rad)
            .map(|(y, r)| y - r)
            .collect();
        Self {
            itae_deg_s: rad_to_deg(itae(&traj.t_s, &err)),
            overshoot_deg: rad_to_deg(overshoot(&traj.theta_rad, start, target)),
            rise_time_s: rise_time(&traj.t_s, &traj.theta_rad, start, target),
            sse_deg: rad_to_deg(steady_state_error(
                &traj.theta_rad,
                &traj.ref_rad,
                Self::SSE_TAIL_FRACTION,
            )),
        }
    }
}
