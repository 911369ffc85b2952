//! Plant models, integrated with fixed sub-steps under a zero-order-hold
//! torque.
//!
//! - [`TwoMass`]: motor and secondary pulleys coupled by the cables (default).
//! - [`Rigid`]: the one-mass model (7)–(9).
//! - [`DoubleIntegrator`]: the nominal model (10).

mod double_integrator;
pub mod friction;
mod params;
mod rigid;
mod two_mass;

pub use double_integrator::DoubleIntegrator;
pub use params::PlantParams;
pub use rigid::Rigid;
pub use two_mass::TwoMass;

use crate::scenario::{ModelKind, Scenario};

/// Standard gravity, m/s².
pub const GRAVITY_M_S2: f64 = 9.80665;

/// A plant driven by the actuator torque at the main joint.
pub trait Plant {
    /// Integrates one fixed sub-step `dt_secs` with `tau_nm` held.
    fn step(&mut self, tau_nm: f64, dt_secs: f64);
    /// Integrates `count` sub-steps with `tau_nm` held: one control period.
    fn step_many(&mut self, tau_nm: f64, dt_secs: f64, count: usize) {
        for _ in 0..count {
            self.step(tau_nm, dt_secs);
        }
    }
    /// The secondary joint angle θs, rad.
    fn angle_rad(&self) -> f64;
    /// The secondary joint velocity θ̇s, rad/s.
    fn velocity_rad_s(&self) -> f64;
    /// The main joint angle θm, rad (equal to θs where the model has one mass).
    fn motor_angle_rad(&self) -> f64;
    /// The main joint velocity θ̇m, rad/s.
    fn motor_velocity_rad_s(&self) -> f64;
    /// Integrates one sub-step with the main joint *following* `theta_m_rad`
    /// (the motor's own position mode, stiff and fast next to the cables),
    /// and returns the torque that took, N·m.
    fn step_position(&mut self, theta_m_rad: f64, dt_secs: f64) -> f64;
}

/// Any of the models, dispatched without allocation.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyPlant {
    /// See [`TwoMass`].
    TwoMass(TwoMass),
    /// See [`Rigid`].
    Rigid(Rigid),
    /// See [`DoubleIntegrator`].
    DoubleIntegrator(DoubleIntegrator),
}

impl AnyPlant {
    /// The plant `scenario.model`, at rest at 0 rad.
    pub fn from_scenario(scenario: &Scenario) -> Self {
        let p = PlantParams::from_scenario(scenario);
        match scenario.model {
            ModelKind::TwoMass => Self::TwoMass(TwoMass::new(p)),
            ModelKind::Rigid => Self::Rigid(Rigid::new(p)),
            ModelKind::DoubleIntegrator => Self::DoubleIntegrator(DoubleIntegrator::new(p)),
        }
    }

    /// The plant `scenario.model`, at rest with the secondary at
    /// `theta_s_rad` (the cables unstretched): where a rig run that did not
    /// start at zero starts.
    pub fn at_rest(scenario: &Scenario, theta_s_rad: f64) -> Self {
        let p = PlantParams::from_scenario(scenario);
        match scenario.model {
            ModelKind::TwoMass => Self::TwoMass(TwoMass::at_rest(p, theta_s_rad)),
            ModelKind::Rigid => Self::Rigid(Rigid::at_rest(p, theta_s_rad)),
            ModelKind::DoubleIntegrator => {
                Self::DoubleIntegrator(DoubleIntegrator::at_rest(p, theta_s_rad))
            }
        }
    }

    fn inner(&self) -> &dyn Plant {
        match self {
            Self::TwoMass(p) => p,
            Self::Rigid(p) => p,
            Self::DoubleIntegrator(p) => p,
        }
    }
}

impl Plant for AnyPlant {
    #[inline]
    fn step(&mut self, tau_nm: f64, dt_secs: f64) {
        match self {
            Self::TwoMass(p) => p.step(tau_nm, dt_secs),
            Self::Rigid(p) => p.step(tau_nm, dt_secs),
            Self::DoubleIntegrator(p) => p.step(tau_nm, dt_secs),
        }
    }

    /// Dispatches once per period rather than once per sub-step.
    fn step_many(&mut self, tau_nm: f64, dt_secs: f64, count: usize) {
        match self {
            Self::TwoMass(p) => p.step_many(tau_nm, dt_secs, count),
            Self::Rigid(p) => p.step_many(tau_nm, dt_secs, count),
            Self::DoubleIntegrator(p) => p.step_many(tau_nm, dt_secs, count),
        }
    }

    fn angle_rad(&self) -> f64 {
        self.inner().angle_rad()
    }

    fn velocity_rad_s(&self) -> f64 {
        self.inner().velocity_rad_s()
    }

    fn motor_angle_rad(&self) -> f64 {
        self.inner().motor_angle_rad()
    }

    fn motor_velocity_rad_s(&self) -> f64 {
        self.inner().motor_velocity_rad_s()
    }

    #[inline]
    fn step_position(&mut self, theta_m_rad: f64, dt_secs: f64) -> f64 {
        match self {
            Self::TwoMass(p) => p.step_position(theta_m_rad, dt_secs),
            Self::Rigid(p) => p.step_position(theta_m_rad, dt_secs),
            Self::DoubleIntegrator(p) => p.step_position(theta_m_rad, dt_secs),
        }
    }
}
