//! The backward difference `(y_k − y_{k−1}) / h`, Matlab's `diff`.

use super::VelocityObserver;

/// Backward-difference velocity, the baseline the paper compares against.
///
/// ```
/// use bowden_core::observer::{BackwardDifference, VelocityObserver};
/// let mut d = BackwardDifference::new(0.005);
/// assert_eq!(d.observe(1.0), 0.0); // no previous sample yet
/// assert_eq!(d.observe(1.01), (1.01 - 1.0) / 0.005);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct BackwardDifference {
    h_secs: f64,
    previous: Option<f64>,
}

impl BackwardDifference {
    /// A differentiator for samples `h_secs` apart.
    pub fn new(h_secs: f64) -> Self {
        Self {
            h_secs,
            previous: None,
        }
    }
}

impl VelocityObserver for BackwardDifference {
    fn observe(&mut self, y: f64) -> f64 {
        let v = self.previous.map_or(0.0, |p| (y - p) / self.h_secs);
        self.previous = Some(y);
        v
    }

    fn advance(&mut self, _accel: f64, _h_secs: f64) {}

    fn position(&self) -> f64 {
        self.previous.unwrap_or(0.0)
    }
}
