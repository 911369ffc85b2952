//! The plant's physical parameters in SI units.

use crate::math::deg_to_rad;
use crate::plant::friction::effective_inertia;
use crate::plant::GRAVITY_M_S2;
use crate::scenario::Scenario;

/// Physical parameters of the actuator, SI. Built from a [`Scenario`]; each
/// field's default and source is in the parameter table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantParams {
    /// True total bending angle φ, rad.
    pub phi_rad: f64,
    /// True friction coefficient μ.
    pub mu: f64,
    /// Tension-independent force F0 of (1), N.
    pub f0_n: f64,
    /// Load mass, kg.
    pub load_kg: f64,
    /// Load arm ℓ, m.
    pub arm_m: f64,
    /// Main pulley radius r_m, m.
    pub rm_m: f64,
    /// Secondary pulley radius r_s, m.
    pub rs_m: f64,
    /// Main joint inertia, kg·m²: the paper's I_m plus the reflected rotor.
    pub im_kgm2: f64,
    /// Secondary joint inertia I_s, kg·m².
    pub is_kgm2: f64,
    /// Torsional cable stiffness seen at the secondary, N·m/rad.
    pub k_cable_nm_per_rad: f64,
    /// Cable damping, N·m·s/rad.
    pub c_cable_nms_per_rad: f64,
    /// Pretension of each cable, N.
    pub pretension_n: f64,
    /// Share of the pretension that rubs in the sheath.
    pub pre_friction: f64,
    /// Total backlash, rad.
    pub backlash_rad: f64,
    /// Coulomb friction independent of φ, N·m.
    pub coulomb0_nm: f64,
    /// Viscous coefficient at φ = 0, N·m·s/rad.
    pub visc0_nms_per_rad: f64,
    /// Viscous growth per turn of bending, N·m·s/rad.
    pub visc1_nms_per_rad: f64,
    /// Breakaway / Coulomb friction ratio.
    pub stiction_ratio: f64,
    /// Stribeck velocity, rad/s.
    pub stribeck_rad_s: f64,
}

impl PlantParams {
    /// The plant part of `s`, converted to SI.
    pub fn from_scenario(s: &Scenario) -> Self {
        Self {
            phi_rad: deg_to_rad(s.phi_deg),
            mu: s.mu,
            f0_n: s.f0_n,
            load_kg: s.load_kg,
            arm_m: s.arm_m,
            rm_m: s.rm_m,
            rs_m: s.rs_m,
            // x + 0 is x to the bit: no rotor, the paper's I_m exactly.
            im_kgm2: s.im_kgm2 + s.rotor_kgm2,
            is_kgm2: s.is_kgm2,
            k_cable_nm_per_rad: s.k_cable_nm_per_rad,
            c_cable_nms_per_rad: s.c_cable_nms_per_rad,
            pretension_n: s.pretension_n,
            pre_friction: s.pre_friction,
            backlash_rad: deg_to_rad(s.backlash_deg),
            coulomb0_nm: s.coulomb0_nm,
            visc0_nms_per_rad: s.visc0_nms_per_rad,
            visc1_nms_per_rad: s.visc1_nms_per_rad,
            stiction_ratio: s.stiction_ratio,
            stribeck_rad_s: s.stribeck_rad_s,
        }
    }

    /// The capstan gain e^{μφ} of the true sheath.
    pub fn capstan_gain(&self) -> f64 {
        libm::exp(self.mu * self.phi_rad)
    }

    /// The effective inertia (8) with the true φ and μ, kg·m².
    pub fn effective_inertia(&self) -> f64 {
        effective_inertia(
            self.im_kgm2,
            self.is_kgm2,
            self.rm_m,
            self.rs_m,
            self.mu,
            self.phi_rad,
        )
    }

    /// The viscous coefficient of f(φ, θ̇) = (b0 + b1 φ/2π) θ̇, N·m·s/rad.
    pub fn viscous(&self) -> f64 {
        self.visc0_nms_per_rad
            + self.visc1_nms_per_rad * self.phi_rad / (2.0 * core::f64::consts::PI)
    }

    /// The Coulomb friction of the sheath and bearings with the joint at rest
    /// and both cables taut, N·m: the bend-independent part, the F0 term of
    /// (6), and the pretension that rubs, `(1 − e^{−μφ}) share · 2 T_pre r_s`.
    /// The rigid plant uses it as its Coulomb level; the two-mass plant adds
    /// the transmitted torque's share once that exceeds the pretension's.
    pub fn static_coulomb_nm(&self) -> f64 {
        let gain = self.capstan_gain();
        self.f0_n * (gain - 1.0) * self.rm_m
            + (1.0 - 1.0 / gain) * self.pre_friction * 2.0 * self.pretension_n * self.rs_m
            + self.coulomb0_nm
    }

    /// The external load τd = m g ℓ sin θs, N·m.
    pub fn load_torque(&self, theta_s_rad: f64) -> f64 {
        // No mass, no load: skip the sine (the plant's sub-step calls this).
        if self.load_kg == 0.0 {
            return 0.0;
        }
        self.load_kg * GRAVITY_M_S2 * self.arm_m * libm::sin(theta_s_rad)
    }
}
