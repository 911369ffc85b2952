//! One control period: measurement in, clamped torque out. The simulator and
//! the hardware loop both run this object, so the rig is driven by exactly
//! the controller and observer that the page simulates.

use crate::controller::{AnyController, ControlInput, Controller, NominalModel, Reference};
use crate::observer::{AnyObserver, BackwardDifference, VelocityObserver};
use crate::scenario::{ObserverInput, Scenario};

/// What one period produced.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoopOutput {
    /// The torque to apply, clamped to ±`tau_max_nm`, N·m.
    pub tau_nm: f64,
    /// The selected observer's velocity estimate, rad/s.
    pub vel_hat_rad_s: f64,
    /// The backward-difference velocity, rad/s (always computed, for σ (22)).
    pub vel_bd_rad_s: f64,
    /// The observer's position estimate x̂1, rad.
    pub pos_hat_rad: f64,
}

/// Controller, observer, backward difference and torque clamp, at period h.
///
/// ```
/// use bowden_core::control_loop::ControlLoop;
/// use bowden_core::controller::Reference;
/// use bowden_core::Scenario;
/// let mut lp = ControlLoop::from_scenario(&Scenario::default(), 0.0);
/// let target = Reference { pos_rad: 1.0, ..Default::default() };
/// let out = lp.step(0.0, target);
/// assert!(out.tau_nm > 0.0 && out.tau_nm <= 2.5);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ControlLoop {
    controller: AnyController,
    observer: AnyObserver,
    difference: BackwardDifference,
    nominal: NominalModel,
    per_rad: f64,
    /// Observer input units per rad/s² of predicted acceleration.
    input_scale: f64,
    h_secs: f64,
    tau_max_nm: f64,
}

impl ControlLoop {
    /// The loop of `scenario`, with the observer starting at the measured
    /// angle `y0_rad`.
    pub fn from_scenario(scenario: &Scenario, y0_rad: f64) -> Self {
        let per_rad = scenario.gain_units.per_rad();
        Self {
            controller: AnyController::from_scenario(scenario),
            observer: AnyObserver::from_scenario(scenario, y0_rad * per_rad),
            difference: BackwardDifference::new(scenario.h_secs()),
            nominal: NominalModel::from_scenario(scenario),
            per_rad,
            input_scale: match scenario.obs_input {
                ObserverInput::Model => per_rad,
                ObserverInput::Law => 1.0,
            },
            h_secs: scenario.h_secs(),
            tau_max_nm: scenario.tau_max_nm,
        }
    }

    /// The torque limit, N·m.
    pub fn tau_max_nm(&self) -> f64 {
        self.tau_max_nm
    }

    /// One closed-loop period at the measurement `y_rad`.
    #[inline]
    pub fn step(&mut self, y_rad: f64, reference: Reference) -> LoopOutput {
        let (vel_hat, vel_bd) = self.estimate(y_rad);
        let input = ControlInput {
            y_rad,
            vel_obs_rad_s: vel_hat,
            vel_bd_rad_s: vel_bd,
            reference,
            h_secs: self.h_secs,
        };
        let command = self.controller.torque(&input);
        self.apply(y_rad, command, vel_hat, vel_bd)
    }

    /// One period in which something else (the motor's own position loop)
    /// chose the torque: the observers still run, on `tau_nm` clamped.
    pub fn observe_open_loop(&mut self, y_rad: f64, tau_nm: f64) -> LoopOutput {
        let (vel_hat, vel_bd) = self.estimate(y_rad);
        self.apply(y_rad, tau_nm, vel_hat, vel_bd)
    }

    /// Clamps the command, advances the observer under it, and reports.
    fn apply(&mut self, y_rad: f64, command_nm: f64, vel_hat: f64, vel_bd: f64) -> LoopOutput {
        let tau = self.clamp(command_nm);
        let pos_hat = self.advance(tau, y_rad);
        LoopOutput {
            tau_nm: tau,
            vel_hat_rad_s: vel_hat,
            vel_bd_rad_s: vel_bd,
            pos_hat_rad: pos_hat,
        }
    }

    /// Clamps to the limit; a non-finite command (a diverged law) becomes 0.
    fn clamp(&self, tau_nm: f64) -> f64 {
        if tau_nm.is_finite() {
            tau_nm.clamp(-self.tau_max_nm, self.tau_max_nm)
        } else {
            0.0
        }
    }

    fn estimate(&mut self, y_rad: f64) -> (f64, f64) {
        let vel_bd = self.difference.observe(y_rad);
        let vel_hat = self.observer.observe(y_rad * self.per_rad) / self.per_rad;
        (vel_hat, vel_bd)
    }

    /// Moves the observer on by the acceleration that (10) predicts for the
    /// applied torque, in the law's units; returns the position estimate at
    /// this sample in rad.
    fn advance(&mut self, tau_nm: f64, y_rad: f64) -> f64 {
        let pos_hat = self.observer.position() / self.per_rad;
        let accel = self.nominal.acceleration(tau_nm, y_rad) * self.input_scale;
        self.observer.advance(accel, self.h_secs);
        pos_hat
    }
}
