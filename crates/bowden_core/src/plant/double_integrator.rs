//! The nominal model (10): `I θ̈ = τa − (r_m/r_s) e^{μφ} τd`, with I from (8).

use super::{Plant, PlantParams};

/// The nominal model (10). Under the feedback linearisation (11) with the
/// true φ and μ it is exactly the double integrator (12) with w = 0: the
/// system of Figs. 3 and 4.
///
/// ```
/// use bowden_core::plant::{DoubleIntegrator, Plant, PlantParams};
/// use bowden_core::Scenario;
/// let params = PlantParams::from_scenario(&Scenario::default());
/// let mut p = DoubleIntegrator::new(params);
/// let inertia = params.effective_inertia();
/// p.step(2.0 * inertia, 1.0); // 2 rad/s² for 1 s
/// assert!((p.angle_rad() - 1.0).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DoubleIntegrator {
    inertia: f64,
    load_gain: f64,
    params: PlantParams,
    theta: f64,
    omega: f64,
}

impl DoubleIntegrator {
    /// At rest at 0 rad.
    pub fn new(params: PlantParams) -> Self {
        Self {
            inertia: params.effective_inertia(),
            load_gain: params.rm_m / params.rs_m * params.capstan_gain(),
            params,
            theta: 0.0,
            omega: 0.0,
        }
    }

    /// At rest at `theta_rad`.
    pub fn at_rest(params: PlantParams, theta_rad: f64) -> Self {
        Self {
            theta: theta_rad,
            ..Self::new(params)
        }
    }
}

impl Plant for DoubleIntegrator {
    fn step(&mut self, tau_nm: f64, dt_secs: f64) {
        // Exact for a held torque and a load frozen over the sub-step.
        let accel = (tau_nm - self.load_gain * self.params.load_torque(self.theta)) / self.inertia;
        self.theta += dt_secs * (self.omega + 0.5 * accel * dt_secs);
        self.omega += accel * dt_secs;
    }

    fn angle_rad(&self) -> f64 {
        self.theta
    }

    fn velocity_rad_s(&self) -> f64 {
        self.omega
    }

    fn motor_angle_rad(&self) -> f64 {
        self.theta
    }

    fn motor_velocity_rad_s(&self) -> f64 {
        self.omega
    }

    fn step_position(&mut self, theta_m_rad: f64, dt_secs: f64) -> f64 {
        let omega = (theta_m_rad - self.theta) / dt_secs;
        let tau = self.inertia * (omega - self.omega) / dt_secs
            + self.load_gain * self.params.load_torque(self.theta);
        self.theta = theta_m_rad;
        self.omega = omega;
        tau
    }
}
