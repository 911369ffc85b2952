//! The nominal model (12) with w = 0: θ̈ = τ / I.

use super::Plant;

/// A pure double integrator with inertia `I`, so that the feedback
/// linearisation (11) makes it exactly ẍ1 = ẋ2d + u. The system of Figs. 3
/// and 4.
///
/// ```
/// use bowden_core::plant::{DoubleIntegrator, Plant};
/// let mut p = DoubleIntegrator::new(2.0);
/// p.step(4.0, 1.0); // 2 rad/s² for 1 s
/// assert_eq!(p.angle_rad(), 1.0);
/// assert_eq!(p.velocity_rad_s(), 2.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DoubleIntegrator {
    inertia: f64,
    theta: f64,
    omega: f64,
}

impl DoubleIntegrator {
    /// At rest at 0 rad, with inertia `inertia` in kg·m².
    pub fn new(inertia: f64) -> Self {
        Self {
            inertia,
            theta: 0.0,
            omega: 0.0,
        }
    }
}

impl Plant for DoubleIntegrator {
    fn step(&mut self, tau_nm: f64, dt_secs: f64) {
        // Exact for a held torque.
        let accel = tau_nm / self.inertia;
        self.theta += dt_secs * (self.omega + 0.5 * accel * dt_secs);
        self.omega += accel * dt_secs;
    }

    fn angle_rad(&self) -> f64 {
        self.theta
    }

    fn velocity_rad_s(&self) -> f64 {
        self.omega
    }

    fn nominal_inertia(&self) -> f64 {
        self.inertia
    }
}
