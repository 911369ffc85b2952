//! The modified (continuous, homogeneous) twisting law (13), in its
//! output-feedback form (18).

use super::{ControlInput, Controller, NominalModel};
use crate::math::sig_pow;
use crate::scenario::{GainUnits, Scenario};

/// Gains of the modified twisting law (13)/(18).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwistingGains {
    /// λ1: weight of the velocity-error term. Usually 4 (6 in Fig. 11).
    pub lambda1: f64,
    /// λ2: weight of the position-error term. Usually 40.
    pub lambda2: f64,
    /// α ∈ (0, 1): the homogeneity exponent. Usually 0.5.
    pub alpha: f64,
}

impl TwistingGains {
    /// `l1`, `l2` and `alpha` of the scenario.
    pub fn from_scenario(s: &Scenario) -> Self {
        Self {
            lambda1: s.l1,
            lambda2: s.l2,
            alpha: s.alpha,
        }
    }
}

impl Default for TwistingGains {
    /// The paper's gains (Sec. V-C).
    fn default() -> Self {
        Self {
            lambda1: 4.0,
            lambda2: 40.0,
            alpha: 0.5,
        }
    }
}

/// The modified twisting controller. It is stateless; the struct only holds
/// its gains.
///
/// ```
/// use bowden_core::controller::{Twisting, TwistingGains};
/// let c = Twisting::new(TwistingGains::default());
/// // At rest, 1 unit above the reference: u = −λ2 · 1^(α/(2−α)) = −40.
/// assert_eq!(c.u(0.0, 1.0), -40.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Twisting {
    gains: TwistingGains,
}

impl Twisting {
    /// A controller with these gains.
    pub fn new(gains: TwistingGains) -> Self {
        Self { gains }
    }

    /// The gains.
    pub fn gains(&self) -> TwistingGains {
        self.gains
    }

    /// The new input u of (12), from the velocity error `x̂2 − x2d` and the
    /// position error `y − x1d`, both in the law's units. (18)
    pub fn u(&self, vel_err: f64, pos_err: f64) -> f64 {
        let TwistingGains {
            lambda1,
            lambda2,
            alpha,
        } = self.gains;
        -lambda1 * sig_pow(vel_err, alpha) - lambda2 * sig_pow(pos_err, alpha / (2.0 - alpha))
    }
}

/// The paper's controller: the twisting law (18) on the observer's velocity,
/// made a torque by the feedback linearisation (11):
/// `τa = I (θ̈d + u) + (r_m/r_s) e^{μφ} τd`, with the assumed φ_ref, μ_ref.
///
/// With `GainUnits::Degrees` the law sees y − x1d in degrees and x̂2 − x2d in
/// °/s, and its output u is used in (11) as it is: the convention of a
/// program that keeps angles in degrees end to end, which is the reading of
/// the paper's gains that lands near Table I (docs/REPRODUCTION.md).
#[derive(Clone, Debug, PartialEq)]
pub struct TwistingController {
    law: Twisting,
    per_rad: f64,
    nominal: NominalModel,
}

impl TwistingController {
    /// A controller with these gains, units and plant model.
    pub fn new(gains: TwistingGains, units: GainUnits, nominal: NominalModel) -> Self {
        Self {
            law: Twisting::new(gains),
            per_rad: units.per_rad(),
            nominal,
        }
    }
}

impl Controller for TwistingController {
    fn torque(&mut self, input: &ControlInput) -> f64 {
        let s = self.per_rad;
        let r = input.reference;
        let u = self.law.u(
            s * (input.vel_obs_rad_s - r.vel_rad_s),
            s * (input.y_rad - r.pos_rad),
        );
        // (11)
        self.nominal.inertia_kgm2 * (r.acc_rad_s2 + u) + self.nominal.load_feedforward(input.y_rad)
    }
}
