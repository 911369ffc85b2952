//! The super-twisting velocity observer with linear terms (15).
//!
//! With the output error `e = y − x̂1` and the known acceleration input
//! `a = ẋ2d + u`, (15) reads (the reference terms cancel because ẋ1d = x2d):
//!
//! ```text
//! x̂1' = x̂2 + k1 |e|^ε sign(e) + k2 e
//! x̂2' = a  + k3 sign(e)       + k4 e
//! ```

use super::VelocityObserver;
use crate::math::{sig_pow, sign};

/// Gains of the super-twisting observer (15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuperTwistingGains {
    /// k1: gain of the `|e|^ε` term. Usually 950 (600 in Fig. 11).
    pub k1: f64,
    /// k2: linear gain on x̂1; (19) asks k2 > 1. Usually 60.
    pub k2: f64,
    /// k3: gain of the sign term on x̂2. Usually 12.
    pub k3: f64,
    /// k4: linear gain on x̂2. Usually 3400.
    pub k4: f64,
    /// ε ∈ [1/2, 2/3] (16). Usually 1/2.
    pub eps: f64,
}

impl SuperTwistingGains {
    /// `k1`–`k4` and `eps` of the scenario.
    pub fn from_scenario(s: &crate::scenario::Scenario) -> Self {
        Self {
            k1: s.k1,
            k2: s.k2,
            k3: s.k3,
            k4: s.k4,
            eps: s.eps,
        }
    }
}

impl Default for SuperTwistingGains {
    /// The paper's gains (Sec. V-C).
    fn default() -> Self {
        Self {
            k1: 950.0,
            k2: 60.0,
            k3: 12.0,
            k4: 3400.0,
            eps: 0.5,
        }
    }
}

/// How (15) is discretised at the control period.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StoDiscretisation {
    /// Explicit (forward) Euler, as the paper apparently ran it. At h = 5 ms
    /// with the paper's gains it settles into a 2-cycle and chatters.
    Explicit,
    /// Implicit Euler, solved exactly each step: chattering-free at any h.
    Implicit,
}

/// The super-twisting observer (15).
///
/// ```
/// use bowden_core::observer::{StoDiscretisation, SuperTwistingGains, SuperTwistingObserver, VelocityObserver};
/// let mut o = SuperTwistingObserver::new(SuperTwistingGains::default(), StoDiscretisation::Implicit, 0.0);
/// // A body moving at 2 units/s: the estimate locks on within a few tens of samples.
/// let h = 0.005;
/// let mut v = 0.0;
/// for k in 0..200 {
///     v = o.observe(2.0 * h * k as f64);
///     o.advance(0.0, h);
/// }
/// assert!((v - 2.0).abs() < 1e-6);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SuperTwistingObserver {
    gains: SuperTwistingGains,
    discretisation: StoDiscretisation,
    x1: f64,
    x2: f64,
    y: f64,
}

impl SuperTwistingObserver {
    /// An observer starting at position `y0`, at rest.
    pub fn new(gains: SuperTwistingGains, discretisation: StoDiscretisation, y0: f64) -> Self {
        Self {
            gains,
            discretisation,
            x1: y0,
            x2: 0.0,
            y: y0,
        }
    }

    /// The estimated velocity x̂2.
    pub fn velocity(&self) -> f64 {
        self.x2
    }

    fn advance_explicit(&mut self, a: f64, h: f64) {
        let SuperTwistingGains {
            k1,
            k2,
            k3,
            k4,
            eps,
        } = self.gains;
        let e = self.y - self.x1;
        let x1 = self.x1 + h * (self.x2 + k1 * sig_pow(e, eps) + k2 * e);
        let x2 = self.x2 + h * (a + k3 * sign(e) + k4 * e);
        self.x1 = x1;
        self.x2 = x2;
    }

    /// Implicit Euler with the output error taken at the new state:
    /// `e = y_k − x̂1_{k+1}`, `ς ∈ Sign(e)` set-valued at 0. Substituting the
    /// x̂2 update into the x̂1 update leaves one scalar equation in e,
    /// `A e + h k1 sig(e)^ε + h² k3 ς = b`, which has exactly one solution.
    fn advance_implicit(&mut self, a: f64, h: f64) {
        let SuperTwistingGains {
            k1,
            k2,
            k3,
            k4,
            eps,
        } = self.gains;
        let big_a = 1.0 + h * k2 + h * h * k4;
        let b = self.y - self.x1 - h * self.x2 - h * h * a;
        let dead_zone = h * h * k3;
        let (e, varsigma) = if libm::fabs(b) <= dead_zone {
            // The sign term absorbs b: the observer sticks to the measurement.
            (0.0, if dead_zone > 0.0 { b / dead_zone } else { 0.0 })
        } else {
            let c = libm::fabs(b) - dead_zone;
            let r = solve_magnitude(big_a, h * k1, eps, c);
            (libm::copysign(r, b), sign(b))
        };
        self.x2 += h * (a + k3 * varsigma + k4 * e);
        self.x1 = self.y - e;
    }
}

/// The unique `r ≥ 0` with `A r + q r^ε = c`, for `A > 0`, `q ≥ 0`, `c > 0`.
///
/// For ε = 1/2 it is a quadratic in √r, solved in the cancellation-free form.
/// Otherwise a bracketed Newton iteration: the function is increasing and
/// concave, so the bracket always holds the root and the iteration ends.
pub(crate) fn solve_magnitude(big_a: f64, q: f64, eps: f64, c: f64) -> f64 {
    if eps == 0.5 {
        // A s² + q s − c = 0 with s = √r; s = 2c / (q + √(q² + 4Ac)).
        let s = 2.0 * c / (q + crate::math::sqrt(q * q + 4.0 * big_a * c));
        return s * s;
    }
    let g = |r: f64| big_a * r + q * libm::pow(r, eps) - c;
    let mut lo = 0.0_f64;
    let mut hi = c / big_a;
    if q > 0.0 {
        hi = hi.min(libm::pow(c / q, 1.0 / eps));
    }
    let mut r = hi;
    for _ in 0..100 {
        let gr = g(r);
        if gr == 0.0 {
            return r;
        }
        if gr > 0.0 {
            hi = r;
        } else {
            lo = r;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
        let slope = big_a + q * eps * libm::pow(r, eps - 1.0);
        let newton = r - gr / slope;
        r = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    r
}

impl VelocityObserver for SuperTwistingObserver {
    fn observe(&mut self, y: f64) -> f64 {
        self.y = y;
        self.x2
    }

    fn advance(&mut self, accel: f64, h_secs: f64) {
        match self.discretisation {
            StoDiscretisation::Explicit => self.advance_explicit(accel, h_secs),
            StoDiscretisation::Implicit => self.advance_implicit(accel, h_secs),
        }
    }

    fn position(&self) -> f64 {
        self.x1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magnitude_solver_satisfies_its_equation() {
        for &eps in &[0.5, 0.55, 0.6, 2.0 / 3.0] {
            for &c in &[1e-12, 1e-6, 1e-2, 1.0, 1e3] {
                let (a, q) = (1.385, 4.75);
                let r = solve_magnitude(a, q, eps, c);
                let residual = a * r + q * libm::pow(r, eps) - c;
                // Relative to c: an absolute bound would let r = 0 pass for
                // the smallest c.
                assert!(
                    libm::fabs(residual) <= 1e-12 * c,
                    "eps {eps} c {c}: {residual}"
                );
            }
        }
    }

    #[test]
    fn implicit_matches_closed_form_when_eps_is_near_half() {
        // The general solver and the closed form agree as ε → 1/2.
        let r_half = solve_magnitude(2.0, 3.0, 0.5, 0.7);
        let r_near = solve_magnitude(2.0, 3.0, 0.5 + 1e-12, 0.7);
        assert!(libm::fabs(r_half - r_near) < 1e-9);
    }
}
