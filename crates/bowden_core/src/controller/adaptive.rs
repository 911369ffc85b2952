//! The adaptive friction-compensation baseline: a documented stand-in.
//!
//! The paper compares against "the friction compensation adaptive controller
//! presented in [9]", whose reference list is not in the text. This is a
//! certainty-equivalence Slotine–Li adaptive law (IJRR 6(3), 1987) with the
//! Coulomb + viscous regressor of adaptive friction compensation for DC
//! drives (Canudas de Wit, Åström, Braun, IEEE J-RA 3(6), 1987). It has the
//! eight parameters the paper counts, and uses the backward-difference
//! velocity, as [9] is said to have no velocity strategy. It is not [9].

use super::{ControlInput, Controller, NominalModel};
use crate::scenario::Scenario;

/// The eight parameters of the adaptive stand-in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveGains {
    /// λ of the sliding variable s = ė + λe, 1/s. Usually 65.
    pub lambda: f64,
    /// K_D on s, N·m·s/rad. Usually 0.18.
    pub kd: f64,
    /// Adaptation gain of Î. Usually 1e-5.
    pub gamma_i: f64,
    /// Adaptation gain of F̂c. Usually 0.01.
    pub gamma_c: f64,
    /// Adaptation gain of F̂v. Usually 1e-3.
    pub gamma_v: f64,
    /// Î(0), kg·m². Usually 0.013.
    pub i0_kgm2: f64,
    /// F̂c(0), N·m. Usually 0.02.
    pub fc0_nm: f64,
    /// F̂v(0), N·m·s/rad. Usually 0.005.
    pub fv0_nms_per_rad: f64,
    /// v_ε of the Coulomb regressor tanh(θ̇/v_ε), rad/s. Usually 0.01.
    pub veps_rad_s: f64,
}

impl AdaptiveGains {
    /// The `ad_*` parameters of the scenario.
    pub fn from_scenario(s: &Scenario) -> Self {
        Self {
            lambda: s.ad_lambda,
            kd: s.ad_kd,
            gamma_i: s.ad_gamma_i,
            gamma_c: s.ad_gamma_c,
            gamma_v: s.ad_gamma_v,
            i0_kgm2: s.ad_i0_kgm2,
            fc0_nm: s.ad_fc0_nm,
            fv0_nms_per_rad: s.ad_fv0_nms_per_rad,
            veps_rad_s: s.ad_veps_rad_s,
        }
    }
}

/// Projection bounds of the estimates [Î, F̂c, F̂v]: physical signs, and
/// ceilings near ten times the plant's values, so that a transient cannot
/// drive Î (which multiplies −λė, a derivative gain) to where the sampled
/// loop goes unstable.
const LOWER: [f64; 3] = [1e-4, 0.0, 0.0];
const UPPER: [f64; 3] = [0.1, 1.0, 0.5];

/// The Slotine–Li adaptive controller:
///
/// ```text
/// e = y − θd,  s = ė + λ e,  θ̈r = θ̈d − λ ė
/// Y = [θ̈r, tanh(θ̇/v_ε), θ̇],  θ̂ = [Î, F̂c, F̂v]
/// τ = Y θ̂ − K_D s + (r_m/r_s) e^{μφ} τd
/// θ̂ ← Proj(θ̂ − h Γ Yᵀ s)
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Adaptive {
    gains: AdaptiveGains,
    nominal: NominalModel,
    estimate: [f64; 3],
}

impl Adaptive {
    /// The controller at its initial estimates.
    pub fn new(gains: AdaptiveGains, nominal: NominalModel) -> Self {
        Self {
            estimate: [gains.i0_kgm2, gains.fc0_nm, gains.fv0_nms_per_rad],
            gains,
            nominal,
        }
    }

    /// The current estimates [Î kg·m², F̂c N·m, F̂v N·m·s/rad].
    pub fn estimate(&self) -> [f64; 3] {
        self.estimate
    }
}

impl Controller for Adaptive {
    fn torque(&mut self, input: &ControlInput) -> f64 {
        let g = self.gains;
        let r = input.reference;
        let v = input.vel_bd_rad_s;
        let e = input.y_rad - r.pos_rad;
        let e_dot = v - r.vel_rad_s;
        let s = e_dot + g.lambda * e;
        let regressor = [
            r.acc_rad_s2 - g.lambda * e_dot,
            libm::tanh(v / g.veps_rad_s),
            v,
        ];
        let model: f64 = regressor
            .iter()
            .zip(&self.estimate)
            .map(|(y, t)| y * t)
            .sum();
        let tau = model - g.kd * s + self.nominal.load_feedforward(input.y_rad);
        let gamma = [g.gamma_i, g.gamma_c, g.gamma_v];
        for i in 0..3 {
            let next = self.estimate[i] - input.h_secs * gamma[i] * regressor[i] * s;
            self.estimate[i] = next.clamp(LOWER[i], UPPER[i]);
        }
        tau
    }
}
