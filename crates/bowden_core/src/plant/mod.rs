//! Plant models, integrated with fixed sub-steps under a zero-order-hold
//! command.

mod double_integrator;

pub use double_integrator::DoubleIntegrator;

/// A plant driven by an actuator torque.
pub trait Plant {
    /// Integrates one fixed sub-step `dt_secs` with the torque `tau_nm` held.
    fn step(&mut self, tau_nm: f64, dt_secs: f64);
    /// The output angle θs, in radians.
    fn angle_rad(&self) -> f64;
    /// The output velocity θ̇s, in rad/s.
    fn velocity_rad_s(&self) -> f64;
    /// The inertia the feedback-linearising torque (11) should assume, in kg·m².
    fn nominal_inertia(&self) -> f64;
}
