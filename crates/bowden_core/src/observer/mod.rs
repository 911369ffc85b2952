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

/// A velocity estimator driven by sampled measurements.
pub trait VelocityObserver {
    /// Takes the measurement `y` at this sample and returns the velocity
    /// estimate for it.
    fn observe(&mut self, y: f64) -> f64;
    /// Advances one period `h_secs` under the applied acceleration input.
    fn advance(&mut self, accel: f64, h_secs: f64);
}
