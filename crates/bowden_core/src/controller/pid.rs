//! The PID baseline of Sec. V-C.

use super::{ControlInput, Controller};
use crate::scenario::{PidVelocity, Scenario};

/// PID gains, on angles in radians and a torque in N·m (each multiplied by
/// [`PidGains::scale`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains {
    /// Kp, N·m/rad. Usually 140.
    pub kp: f64,
    /// Ki, N·m/(rad·s). Usually 1.
    pub ki: f64,
    /// Kd, N·m·s/rad. Usually 4.
    pub kd: f64,
    /// N·m per unit of the PID's sum on errors in rad: 1 for SI gains, more
    /// for gains in the LK motor's counts per degree
    /// ([`crate::PidUnits`]).
    pub scale: f64,
}

impl PidGains {
    /// `kp`, `ki` and `kd` of the scenario, in its `pid_units`.
    pub fn from_scenario(s: &Scenario) -> Self {
        Self {
            kp: s.kp,
            ki: s.ki,
            kd: s.kd,
            scale: s.pid_units.torque_per_si_unit(s.kt_nm_per_a, s.gear),
        }
    }
}

/// A plain PID on the torque: `τ = Kp e + Ki ∫e dt + Kd ė`, e = θd − y, with
/// the integral by rectangles at the control period and no anti-windup, as a
/// plain PID has none.
///
/// ```
/// use bowden_core::controller::{ControlInput, Controller, Pid, PidGains, Reference};
/// use bowden_core::PidVelocity;
/// let mut pid = Pid::new(PidGains { kp: 2.0, ki: 10.0, kd: 0.5, scale: 1.0 }, PidVelocity::Diff);
/// let input = ControlInput {
///     y_rad: 0.0, vel_obs_rad_s: 0.0, vel_bd_rad_s: -1.0, h_secs: 0.1,
///     reference: Reference { pos_rad: 1.0, ..Default::default() },
/// };
/// // 2·1 + 10·(1·0.1) + 0.5·(0 − (−1))
/// assert_eq!(pid.torque(&input), 2.0 + 1.0 + 0.5);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Pid {
    gains: PidGains,
    velocity: PidVelocity,
    integral: f64,
}

impl Pid {
    /// A PID at rest, taking its velocity from `velocity`.
    pub fn new(gains: PidGains, velocity: PidVelocity) -> Self {
        Self {
            gains,
            velocity,
            integral: 0.0,
        }
    }
}

impl Controller for Pid {
    fn torque(&mut self, input: &ControlInput) -> f64 {
        let r = input.reference;
        let e = r.pos_rad - input.y_rad;
        let v = match self.velocity {
            PidVelocity::Diff => input.vel_bd_rad_s,
            PidVelocity::Observer => input.vel_obs_rad_s,
        };
        self.integral += e * input.h_secs;
        let g = self.gains;
        // x · 1 is x to the bit, so SI gains give exactly the unscaled sum.
        g.scale * (g.kp * e + g.ki * self.integral + g.kd * (r.vel_rad_s - v))
    }
}
