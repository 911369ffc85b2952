//! The one-mass model (7)–(9), θs ≈ θm.

use super::friction::{friction_step, stribeck};
use super::{Plant, PlantParams};

/// The one-mass model (9):
/// `I θ̈s = τa − (r_m/r_s) e^{μφ} τd − f(φ, θ̇s) − F0 (e^{μφ} − 1) r_m δs`,
/// with I from (8). The Coulomb term acts against the motion (δs as sgn θ̇s;
/// (4)'s 0/1 form makes δm/δs undefined when moving backwards) with stiction
/// at rest. Its level is the plant's friction at rest
/// ([`PlantParams::static_coulomb_nm`]): the F0 term F0 (e^{μφ} − 1) r_m,
/// plus the pretension that rubs and the bend-independent Coulomb of the
/// calibrated plant.
#[derive(Clone, Debug, PartialEq)]
pub struct Rigid {
    params: PlantParams,
    inertia: f64,
    load_gain: f64,
    coulomb_nm: f64,
    viscous: f64,
    theta: f64,
    omega: f64,
}

impl Rigid {
    /// At rest at 0 rad.
    pub fn new(params: PlantParams) -> Self {
        let gain = params.capstan_gain();
        Self {
            inertia: params.effective_inertia(),
            load_gain: params.rm_m / params.rs_m * gain,
            coulomb_nm: params.static_coulomb_nm(),
            viscous: params.viscous(),
            params,
            theta: 0.0,
            omega: 0.0,
        }
    }
}

impl Plant for Rigid {
    fn step(&mut self, tau_nm: f64, dt_secs: f64) {
        let a = self.inertia / dt_secs;
        let q = a * self.omega + tau_nm - self.load_gain * self.params.load_torque(self.theta);
        let stick = self.params.stiction_ratio * self.coulomb_nm;
        let slide = stribeck(
            self.coulomb_nm,
            stick,
            self.params.stribeck_rad_s,
            self.omega,
        );
        self.omega = friction_step(q, a + self.viscous, stick, slide);
        self.theta += dt_secs * self.omega;
    }

    fn angle_rad(&self) -> f64 {
        self.theta
    }

    fn velocity_rad_s(&self) -> f64 {
        self.omega
    }

    fn motor_angle_rad(&self) -> f64 {
        self.theta * self.params.rs_m / self.params.rm_m
    }

    fn motor_velocity_rad_s(&self) -> f64 {
        self.omega * self.params.rs_m / self.params.rm_m
    }

    fn step_position(&mut self, theta_m_rad: f64, dt_secs: f64) -> f64 {
        // One mass: the secondary follows the motor exactly.
        let theta = theta_m_rad * self.params.rm_m / self.params.rs_m;
        let omega = (theta - self.theta) / dt_secs;
        let friction = self.coulomb_nm * crate::math::sign(omega) + self.viscous * omega;
        let tau = self.inertia * (omega - self.omega) / dt_secs
            + self.load_gain * self.params.load_torque(self.theta)
            + friction;
        self.theta = theta;
        self.omega = omega;
        tau
    }
}
