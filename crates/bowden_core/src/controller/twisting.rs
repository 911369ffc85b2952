//! The modified (continuous, homogeneous) twisting law (13), in its
//! output-feedback form (18).

use crate::math::sig_pow;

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
