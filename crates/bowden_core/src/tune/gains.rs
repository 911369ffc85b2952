//! The tuned gains, and the coordinates the search moves them in: margins
//! above the bounds of (13), (14) and (19).

use crate::params::{ParamKind, ParamSpec};
use crate::scenario::{GainUnits, Scenario};

/// The keys the tune sets, in its coordinates' order. `eps` follows α by
/// (16), ε = 1 − α, and is reported beside them.
pub const TUNED_KEYS: [&str; 7] = ["l1", "l2", "alpha", "k1", "k2", "k3", "k4"];

/// The seven tuned gains (and ε = 1 − α by (16)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// λ1, λ2, α, k1, k2, k3, k4, in the order of [`TUNED_KEYS`].
    pub values: [f64; 7],
}

/// The bounds the gains are built above: λ0 for the controller's (14) and
/// for the observer's (19), in the tune's units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Bounds {
    pub(super) lambda0_ctrl: f64,
    pub(super) lambda0_obs: f64,
}

/// α's range: (16) asks α = 1 − ε with ε in [1/2, 2/3], the table's ε;
/// the lower end rounded up to 4 decimals, so that ε = 1 − α, rounded to
/// 4 digits too, stays within the table.
fn alpha_range() -> (f64, f64) {
    let eps_max = match ParamSpec::find("eps").map(|s| s.kind) {
        Some(ParamKind::Number { max, .. }) => max,
        _ => 2.0 / 3.0,
    };
    (libm::ceil((1.0 - eps_max) * 1e4) / 1e4, 0.5)
}

/// `v` to 4 significant digits, as the shortest decimal that reads back to
/// it: a link of tuned gains stays short.
pub(super) fn four_digits(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = crate::math::floor(libm::log10(libm::fabs(v))) as i32;
    let k = 3 - e;
    let pow = |n: i32| (0..n.unsigned_abs().min(22)).fold(1.0, |p, _| p * 10.0);
    if k >= 0 {
        libm::round(v * pow(k)) / pow(k)
    } else {
        libm::round(v / pow(-k)) * pow(-k)
    }
}

impl Gains {
    /// The gains of a scenario, as they are.
    pub fn of(s: &Scenario) -> Self {
        Self {
            values: [s.l1, s.l2, s.alpha, s.k1, s.k2, s.k3, s.k4],
        }
    }

    /// The gains of the same controller in `to` units. With `obs_input =
    /// model` the runs are the same but for rounding: in degrees the laws
    /// see angles 180/π times larger and their output is used as it is, so
    /// λ1 scales by (180/π)^α, λ2 by (180/π)^(α/(2−α)), k1 by
    /// (180/π)^(ε−1) and k3 by π/180 (k2 and k4 are linear).
    pub fn converted(self, eps: f64, from: GainUnits, to: GainUnits) -> Self {
        let k = from.per_rad() / to.per_rad();
        if k == 1.0 {
            return self;
        }
        let [l1, l2, a, k1, k2, k3, k4] = self.values;
        Self {
            values: [
                l1 * libm::pow(k, a),
                l2 * libm::pow(k, a / (2.0 - a)),
                a,
                k1 * libm::pow(k, eps - 1.0),
                k2,
                k3 / k,
                k4,
            ],
        }
    }

    /// The gains at coordinates `u`: each bound of (13), (14) and (19) plus
    /// a margin e^u, α clamped to its range by (16), every value rounded
    /// to 4 digits.
    pub(super) fn of_coordinates(u: &[f64; 7], b: Bounds) -> Self {
        let (a_lo, a_hi) = alpha_range();
        let r = four_digits;
        let l1 = r(b.lambda0_ctrl + libm::exp(u[0]));
        let l2 = r(l1 + libm::exp(u[1]));
        let alpha = r(u[2].clamp(a_lo, a_hi)).clamp(a_lo, a_hi);
        let k1 = r(libm::exp(u[3]));
        let k2 = r(1.0 + libm::exp(u[4]));
        let l0 = b.lambda0_obs;
        let k3_min = libm::fmax(l0 * k1 / k2, l0 * (l0 + k2) / k1);
        let k3 = r(k3_min + libm::exp(u[5]));
        let k4 = r(l0 * (l0 + k2) / k2 + libm::exp(u[6]));
        Self {
            values: [l1, l2, alpha, k1, k2, k3, k4],
        }
    }

    /// The coordinates of these gains; a margin that is not positive (the
    /// gains break a bound) becomes 5 % of the bound, so the search starts
    /// at the nearest gains that keep it.
    pub(super) fn coordinates(&self, b: Bounds) -> [f64; 7] {
        let [l1, l2, alpha, k1, k2, k3, k4] = self.values;
        let margin = |v: f64, min: f64| {
            let floor = if min > 0.0 { 0.05 * min } else { 1e-3 };
            libm::log(libm::fmax(v - min, floor))
        };
        let l1m = b.lambda0_ctrl + libm::fmax(l1 - b.lambda0_ctrl, 0.05 * b.lambda0_ctrl.max(1e-3));
        let k1 = libm::fmax(k1, 1e-3);
        let k2 = libm::fmax(k2, 1.0 + 1e-3);
        let l0 = b.lambda0_obs;
        let k3_min = libm::fmax(l0 * k1 / k2, l0 * (l0 + k2) / k1);
        [
            margin(l1, b.lambda0_ctrl),
            margin(l2, l1m),
            alpha,
            libm::log(k1),
            libm::log(k2 - 1.0),
            margin(k3, k3_min),
            margin(k4, l0 * (l0 + k2) / k2),
        ]
    }

    /// `s` with these gains, ε = 1 − α, in `units`.
    pub fn apply(&self, s: &mut Scenario, units: GainUnits) {
        let [l1, l2, alpha, k1, k2, k3, k4] = self.values;
        s.l1 = l1;
        s.l2 = l2;
        s.alpha = alpha;
        s.eps = four_digits(1.0 - alpha);
        s.k1 = k1;
        s.k2 = k2;
        s.k3 = k3;
        s.k4 = k4;
        s.gain_units = units;
    }

    /// Whether every value is within its row of the parameter table.
    pub(super) fn within_table(&self) -> bool {
        let eps = four_digits(1.0 - self.values[2]);
        TUNED_KEYS
            .iter()
            .zip(self.values)
            .chain(core::iter::once((&"eps", eps)))
            .all(|(key, v)| match ParamSpec::find(key).map(|s| s.kind) {
                Some(ParamKind::Number { min, max, .. }) => v.is_finite() && min <= v && v <= max,
                _ => false,
            })
    }
}
