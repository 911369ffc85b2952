//! The controller's model of the plant: the nominal model (10) with the
//! *assumed* bending angle and friction coefficient.

use crate::math::deg_to_rad;
use crate::plant::friction::effective_inertia;
use crate::plant::GRAVITY_M_S2;
use crate::scenario::{LoadCompensation, Scenario};

/// What the feedback linearisation (11) believes: the inertia (8) and the
/// load gain (r_m/r_s) e^{μφ}, both with φ_ref and μ_ref rather than the
/// plant's true φ and μ. The gap between the two is the paper's point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NominalModel {
    /// The assumed effective inertia I(φ_ref, μ_ref), kg·m².
    pub inertia_kgm2: f64,
    /// The assumed load gain (r_m/r_s) e^{μ_ref φ_ref}.
    pub load_gain: f64,
    /// The known load m g ℓ, N·m (times sin θ).
    pub load_amplitude_nm: f64,
}

impl NominalModel {
    /// The model with the scenario's assumed φ (`phi_ref_deg`, or the true φ
    /// with `phi_ref_src = true`), `mu_ref` and the known
    /// geometry and load.
    pub fn from_scenario(s: &Scenario) -> Self {
        let phi_ref = deg_to_rad(s.assumed_phi_deg());
        Self {
            inertia_kgm2: effective_inertia(
                s.im_kgm2, s.is_kgm2, s.rm_m, s.rs_m, s.mu_ref, phi_ref,
            ),
            load_gain: s.rm_m / s.rs_m * libm::exp(s.mu_ref * phi_ref),
            load_amplitude_nm: match s.load_comp {
                LoadCompensation::Known => s.load_kg * GRAVITY_M_S2 * s.arm_m,
                LoadCompensation::None => 0.0,
            },
        }
    }

    /// The load compensation of (11), (r_m/r_s) e^{μφ} τd, at the measured angle, N·m.
    pub fn load_feedforward(&self, y_rad: f64) -> f64 {
        if self.load_amplitude_nm == 0.0 {
            return 0.0;
        }
        self.load_gain * self.load_amplitude_nm * libm::sin(y_rad)
    }

    /// The acceleration (10) predicts for an applied torque, rad/s²: what the
    /// super-twisting observer is given as its known input.
    pub fn acceleration(&self, tau_nm: f64, y_rad: f64) -> f64 {
        (tau_nm - self.load_feedforward(y_rad)) / self.inertia_kgm2
    }
}
