//! Controllers. Each turns a measurement, velocity estimates and a reference
//! into a torque; none knows whether the measurement came from the plant
//! model or from a CAN frame, so the hardware loop reuses the same objects.

mod adaptive;
mod nominal;
mod pid;
mod twisting;

pub use adaptive::{Adaptive, AdaptiveGains};
pub use nominal::NominalModel;
pub use pid::{Pid, PidGains};
pub use twisting::{Twisting, TwistingController, TwistingGains};

use crate::scenario::{ControllerKind, Scenario};

/// The desired trajectory at one sample: θd, θ̇d, θ̈d in SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reference {
    /// θd, rad.
    pub pos_rad: f64,
    /// θ̇d, rad/s.
    pub vel_rad_s: f64,
    /// θ̈d, rad/s².
    pub acc_rad_s2: f64,
}

/// What a controller sees at one control sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlInput {
    /// The measured angle y, rad.
    pub y_rad: f64,
    /// The selected observer's velocity estimate x̂2, rad/s.
    pub vel_obs_rad_s: f64,
    /// The backward-difference velocity, rad/s.
    pub vel_bd_rad_s: f64,
    /// The reference at this sample.
    pub reference: Reference,
    /// The control period h, s.
    pub h_secs: f64,
}

/// A control law: a torque command from one sample. Stateful laws (integral,
/// adaptation) update their state here, once per call.
pub trait Controller {
    /// The torque command τa, N·m, before the actuator's clamp.
    fn torque(&mut self, input: &ControlInput) -> f64;
}

/// Any of the controllers, dispatched without allocation.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyController {
    /// See [`TwistingController`].
    Twisting(TwistingController),
    /// See [`Pid`].
    Pid(Pid),
    /// See [`Adaptive`].
    Adaptive(Adaptive),
}

impl AnyController {
    /// The controller `scenario.ctrl` with the scenario's gains.
    pub fn from_scenario(scenario: &Scenario) -> Self {
        let nominal = NominalModel::from_scenario(scenario);
        match scenario.ctrl {
            ControllerKind::Twisting => Self::Twisting(TwistingController::new(
                TwistingGains::from_scenario(scenario),
                scenario.gain_units,
                nominal,
            )),
            ControllerKind::Pid => Self::Pid(Pid::new(
                PidGains::from_scenario(scenario),
                scenario.pid_vel,
            )),
            ControllerKind::Adaptive => Self::Adaptive(Adaptive::new(
                AdaptiveGains::from_scenario(scenario),
                nominal,
            )),
        }
    }
}

impl Controller for AnyController {
    #[inline]
    fn torque(&mut self, input: &ControlInput) -> f64 {
        match self {
            Self::Twisting(c) => c.torque(input),
            Self::Pid(c) => c.torque(input),
            Self::Adaptive(c) => c.torque(input),
        }
    }
}
