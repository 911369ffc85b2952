//! Velocity observers: the super-twisting observer (15) in two
//! discretisations, and the backward difference as the baseline.
//!
//! Every observer is used in two calls per control period k:
//! [`VelocityObserver::observe`] takes the measurement y_k and returns the
//! velocity estimate used by the controller at k;
//! [`VelocityObserver::advance`] then takes the applied acceleration input
//! (ẋ2d + u)_k and moves the observer to k + 1.

mod backward_difference;
mod super_twisting;

pub use backward_difference::BackwardDifference;
pub use super_twisting::{StoDiscretisation, SuperTwistingGains, SuperTwistingObserver};

use crate::scenario::{ObserverKind, Scenario};

/// A velocity estimator driven by sampled measurements.
pub trait VelocityObserver {
    /// Takes the measurement `y` at this sample and returns the velocity
    /// estimate for it.
    fn observe(&mut self, y: f64) -> f64;
    /// Advances one period `h_secs` under the applied acceleration input.
    fn advance(&mut self, accel: f64, h_secs: f64);
    /// The position estimate x̂1 at this sample.
    fn position(&self) -> f64;
}

/// Any of the observers, dispatched without allocation.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyObserver {
    /// See [`SuperTwistingObserver`].
    SuperTwisting(SuperTwistingObserver),
    /// See [`BackwardDifference`].
    BackwardDifference(BackwardDifference),
}

impl AnyObserver {
    /// The observer `scenario.obs`, starting at `y0` (in the law's units).
    pub fn from_scenario(scenario: &Scenario, y0: f64) -> Self {
        let gains = SuperTwistingGains::from_scenario(scenario);
        match scenario.obs {
            ObserverKind::StoImplicit => Self::SuperTwisting(SuperTwistingObserver::new(
                gains,
                StoDiscretisation::Implicit,
                y0,
            )),
            ObserverKind::StoExplicit => Self::SuperTwisting(SuperTwistingObserver::new(
                gains,
                StoDiscretisation::Explicit,
                y0,
            )),
            ObserverKind::Diff => {
                Self::BackwardDifference(BackwardDifference::new(scenario.h_secs()))
            }
        }
    }
}

impl VelocityObserver for AnyObserver {
    #[inline]
    fn observe(&mut self, y: f64) -> f64 {
        match self {
            Self::SuperTwisting(o) => o.observe(y),
            Self::BackwardDifference(o) => o.observe(y),
        }
    }

    #[inline]
    fn advance(&mut self, accel: f64, h_secs: f64) {
        match self {
            Self::SuperTwisting(o) => o.advance(accel, h_secs),
            Self::BackwardDifference(o) => o.advance(accel, h_secs),
        }
    }

    fn position(&self) -> f64 {
        match self {
            Self::SuperTwisting(o) => o.position(),
            Self::BackwardDifference(o) => o.position(),
        }
    }
}
