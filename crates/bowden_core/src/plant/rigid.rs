//! The one-mass model (7)–(9), θs ≈ θm.

use super::friction::{friction_step_scaled, stribeck_cut, stribeck_with};
use super::{Plant, PlantParams};
use crate::math::exp_neg_small_first;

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
    /// The stiction level, N·m.
    stick_nm: f64,
    /// 1 / ω_St, s/rad.
    per_stribeck: f64,
    /// [`stribeck_cut`] of the stiction ratio.
    stribeck_cut: f64,
    /// The sub-step dt of `a` and `inv_d`, s.
    dt: f64,
    /// I / dt.
    a: f64,
    /// 1 / (I / dt + viscous).
    inv_d: f64,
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
            stick_nm: params.stiction_ratio * params.static_coulomb_nm(),
            per_stribeck: 1.0 / params.stribeck_rad_s,
            stribeck_cut: stribeck_cut(params.stiction_ratio),
            dt: f64::NAN,
            a: 0.0,
            inv_d: 0.0,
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

    /// The sub-step's coefficients for `dt`, made when dt changes.
    fn prepare(&mut self, dt: f64) {
        if self.dt != dt {
            self.dt = dt;
            self.a = self.inertia / dt;
            self.inv_d = 1.0 / (self.a + self.viscous);
        }
    }

    /// One sub-step; true when the joint was at rest and stuck again (so
    /// every later sub-step under the same torque changes no bit). `LOAD`:
    /// whether there is a load; without one its torque is not summed, which
    /// gives the same bits (the load's gain is positive and finite, so the
    /// term it would subtract is +0) and one operation less on the chain.
    #[inline(always)]
    fn substep<const LOAD: bool>(&mut self, tau_nm: f64, dt_secs: f64) -> bool {
        let driven = self.a * self.omega + tau_nm;
        let q = if LOAD {
            driven - self.load_gain * self.params.load_torque(self.theta)
        } else {
            driven
        };
        let stick = self.stick_nm;
        let stuck_at_rest = if libm::fabs(q) <= stick {
            // It sticks: the Stribeck level cannot change the outcome.
            let resting = self.omega == 0.0;
            self.omega = 0.0;
            resting
        } else {
            let slide = stribeck_with(
                exp_neg_small_first,
                self.coulomb_nm,
                stick,
                self.per_stribeck,
                self.stribeck_cut,
                self.omega,
            );
            self.omega = friction_step_scaled(q, self.inv_d, stick, slide);
            false
        };
        self.theta += dt_secs * self.omega;
        stuck_at_rest
    }

    /// `count` sub-steps under the held torque, dt prepared.
    #[inline(never)]
    fn substeps<const LOAD: bool>(&mut self, tau_nm: f64, dt_secs: f64, count: usize) {
        for _ in 0..count {
            // At rest and still stuck under the same held torque: every
            // later sub-step of the period meets the same q (ω = 0, θ
            // unchanged, the same τ) and sticks again, changing no bit
            // (this one already made θ = −0 into +0). At 360° most periods
            // end here. Only the sticking branch pays for the check.
            if self.substep::<LOAD>(tau_nm, dt_secs) {
                break;
            }
        }
    }
}

impl Plant for Rigid {
    fn step(&mut self, tau_nm: f64, dt_secs: f64) {
        self.step_many(tau_nm, dt_secs, 1);
    }

    fn step_many(&mut self, tau_nm: f64, dt_secs: f64, count: usize) {
        self.prepare(dt_secs);
        if self.params.load_kg != 0.0 {
            self.substeps::<true>(tau_nm, dt_secs, count);
        } else {
            self.substeps::<false>(tau_nm, dt_secs, count);
        }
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
