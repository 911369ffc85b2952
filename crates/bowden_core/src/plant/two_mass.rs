//! Motor side and secondary side coupled by the two pretensioned cables.

use super::friction::{friction_step_scaled, stribeck, stribeck_cut};
use super::{Plant, PlantParams};

/// The two-mass model. With ρ = r_m/r_s and the cable stretch seen at the
/// secondary, Δ = ρ θm − θs:
///
/// ```text
/// I_m θ̈m = τa − ρ τc                 (I_m: the joint plus the reflected rotor)
/// I_s θ̈s = τc − T_f − f(φ) θ̇s − τd
/// τc     = K(τc) · dz(Δ) + c · (ρ θ̇m − θ̇s)     (dz: the backlash dead zone)
/// T_f    : Coulomb + stiction + Stribeck at the level
///          T_C = c0 + r_s F0 (e^{μφ} − 1) + (1 − e^{−μφ}) max(s · 2 T_pre r_s, |τc|)
/// ```
///
/// T_C is the capstan law (1) applied to the sheath: a bend-independent
/// Coulomb term c0 (the bearings), the tension-independent F0 term as in
/// (6), and the share 1 − e^{−μφ} of the tension that rubs: a pair of
/// antagonistic cables rubs with the sum of their tensions, which is the
/// pretension (its share s that presses on the sheath) until the transmitted
/// torque exceeds it. While |τc| < 2 T_pre r_s both cables carry load and
/// the stiffness is K; beyond that the unloaded cable goes slack and only one
/// carries it, K/2. This lumped form is an inference, calibrated to the
/// paper's numbers (`docs/REPRODUCTION.md`).
///
/// Each sub-step is implicit Euler in the velocities, with the friction
/// solved as a set-valued law, so it is stable for any stiffness, damping and
/// friction level the parameter table allows. (Implicit Euler adds a
/// numerical damping of K·dt to the cable: 0.17 N·m·s/rad at the defaults,
/// nine times the cable's own. The calibration was fitted with it, so the
/// results move with the sub-step: docs/BENCHMARKS.md, "The coarser
/// sub-step, tried and not kept".)
#[derive(Clone, Debug, PartialEq)]
pub struct TwoMass {
    params: PlantParams,
    rho: f64,
    viscous: f64,
    /// The tension-independent part of T_C, N·m.
    coulomb_base_nm: f64,
    /// The cable torque beyond which one cable goes slack, N·m.
    slack_nm: f64,
    /// The share of |τc| that the sheath loses, 1 − e^{−μφ}.
    coulomb_share: f64,
    /// The cable torque the pretension makes rub at rest, N·m.
    pre_floor_nm: f64,
    /// 1 / ω_St, s/rad.
    per_stribeck: f64,
    /// [`stribeck_cut`] of the stiction ratio.
    stribeck_cut: f64,
    theta_m: f64,
    omega_m: f64,
    theta_s: f64,
    omega_s: f64,
    tau_c: f64,
    table: CableTable,
}

impl TwoMass {
    /// At rest at 0 rad, cables at pretension.
    pub fn new(params: PlantParams) -> Self {
        let gain = params.capstan_gain();
        let loss = 1.0 - 1.0 / gain;
        Self {
            rho: params.rm_m / params.rs_m,
            viscous: params.viscous(),
            coulomb_base_nm: params.rs_m * params.f0_n * (gain - 1.0) + params.coulomb0_nm,
            slack_nm: 2.0 * params.pretension_n * params.rs_m,
            coulomb_share: loss,
            pre_floor_nm: params.pre_friction * 2.0 * params.pretension_n * params.rs_m,
            per_stribeck: 1.0 / params.stribeck_rad_s,
            stribeck_cut: stribeck_cut(params.stiction_ratio),
            params,
            theta_m: 0.0,
            omega_m: 0.0,
            theta_s: 0.0,
            omega_s: 0.0,
            tau_c: 0.0,
            table: CableTable {
                dt: f64::NAN,
                sets: [Coefficients::default(); 3],
            },
        }
    }

    /// At rest with the secondary at `theta_s_rad` and the cables at
    /// pretension, unstretched: the main pulley at θs / ρ.
    pub fn at_rest(params: PlantParams, theta_s_rad: f64) -> Self {
        let mut plant = Self::new(params);
        plant.theta_s = theta_s_rad;
        plant.theta_m = theta_s_rad / plant.rho;
        plant
    }

    /// The torque the cables transmit to the secondary, N·m (last sub-step).
    pub fn cable_torque_nm(&self) -> f64 {
        self.tau_c
    }
}

/// The sub-step's matrix coefficients for one state of the cable, with
/// their divisions done once.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Coefficients {
    /// The implicit cable damping C (cable damping plus K·dt; 0 in the gap).
    c: f64,
    a: f64,
    b: f64,
    /// 1 / (a + ρ²C).
    inv_am: f64,
    /// ρ C / (a + ρ²C).
    rc_over_am: f64,
    /// 1 / D.
    inv_d: f64,
    /// 1 / (b + f(φ) + C): the secondary's D when the motor's position is
    /// prescribed ([`Plant::step_position`]).
    inv_d_position: f64,
}

/// The cable's states: inside the backlash gap, both cables taut, one slack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum CableState {
    Gap = 0,
    Taut = 1,
    Slack = 2,
}

/// The coefficients of the three cable states at one sub-step dt: a cable
/// that dithers across the backlash gap or the slack point switches between
/// them without a division.
#[derive(Clone, Copy, Debug, PartialEq)]
struct CableTable {
    dt: f64,
    sets: [Coefficients; 3],
}

impl TwoMass {
    /// Makes the table for `dt` unless it is the one held (it changes once
    /// a period with sample-time jitter, else never).
    fn prepare(&mut self, dt: f64) {
        if self.table.dt != dt {
            let p = &self.params;
            let set = |c: f64| {
                let a = p.im_kgm2 / dt;
                let b = p.is_kgm2 / dt;
                let am = a + self.rho * self.rho * c;
                let d = b + self.viscous + c * a / am;
                Coefficients {
                    c,
                    a,
                    b,
                    inv_am: 1.0 / am,
                    rc_over_am: self.rho * c / am,
                    inv_d: 1.0 / d,
                    inv_d_position: 1.0 / (b + self.viscous + c),
                }
            };
            let k = p.k_cable_nm_per_rad;
            self.table = CableTable {
                dt,
                sets: [
                    set(0.0),
                    set(p.c_cable_nms_per_rad + k * dt),
                    set(p.c_cable_nms_per_rad + 0.5 * k * dt),
                ],
            };
        }
    }

    /// The cable's spring torque at stretch `delta` and its state: nothing
    /// is transmitted inside the backlash gap, damping included, and one
    /// slack cable halves the stiffness (decided on the last τc).
    fn cable(&self, delta: f64, tau_c: f64) -> (f64, CableState) {
        let p = &self.params;
        let half_gap = 0.5 * p.backlash_rad;
        if libm::fabs(delta) <= half_gap && half_gap > 0.0 {
            return (0.0, CableState::Gap);
        }
        // Chosen by arithmetic, not a branch: the twisting law's dither
        // takes τc across the slack point at random.
        let slack = libm::fabs(tau_c) > self.slack_nm;
        let k = p.k_cable_nm_per_rad * [1.0, 0.5][slack as usize];
        let state = [CableState::Taut, CableState::Slack][slack as usize];
        (k * (delta - libm::copysign(half_gap, delta)), state)
    }

    /// The stiction level at the last cable torque, and the Coulomb level it
    /// is a multiple of.
    fn friction_levels(&self, tau_c: f64) -> (f64, f64) {
        // `f64::max` of the two, the floor never NaN, without its NaN
        // handling on the sub-step.
        let t = libm::fabs(tau_c);
        let rubbing = if t > self.pre_floor_nm {
            t
        } else {
            self.pre_floor_nm
        };
        let coulomb = self.coulomb_base_nm + self.coulomb_share * rubbing;
        (self.params.stiction_ratio * coulomb, coulomb)
    }
}

impl TwoMass {
    /// The secondary's new rate ω_s' from D ω_s' = Q − T_f (`inv_d` = 1/D)
    /// under the set-valued friction at the last cable torque `tau_c` and
    /// the last rate `omega_s`.
    #[inline(always)]
    fn rate_under_friction(&self, q: f64, inv_d: f64, tau_c: f64, omega_s: f64) -> f64 {
        let (stick, coulomb) = self.friction_levels(tau_c);
        if libm::fabs(q) <= stick {
            // It sticks: the Stribeck level, the one costly call of the
            // sub-step, cannot change the outcome (`friction_step`).
            0.0
        } else {
            let slide = stribeck(
                coulomb,
                stick,
                self.per_stribeck,
                self.stribeck_cut,
                omega_s,
            );
            friction_step_scaled(q, inv_d, stick, slide)
        }
    }

    /// One sub-step from `m`, the table prepared for `dt`. `LOAD`: whether
    /// there is a load to sum (else its torque is 0), `BENT`: whether the
    /// sheath rubs (else the friction step is the plain division); both are
    /// constant through a run, so each loop is compiled for its case.
    #[inline(always)]
    fn substep<const LOAD: bool, const BENT: bool>(
        &self,
        m: Motion,
        tau_nm: f64,
        dt: f64,
    ) -> Motion {
        let rho = self.rho;
        // τc = spring + C·ν' with ν' = ρ ω_m' − ω_s' (implicit in the rates).
        let (spring, state) = self.cable(rho * m.theta_m - m.theta_s, m.tau_c);
        let Coefficients {
            c,
            a,
            b,
            inv_am,
            rc_over_am,
            inv_d,
            ..
        } = self.table.sets[state as usize];
        // Motor: (a + ρ²C) ω_m' = a ω_m + τa − ρ spring + ρ C ω_s'.
        let m0 = a * m.omega_m + tau_nm - rho * spring;
        // Secondary, with ω_m' eliminated: D ω_s' = Q − T_f.
        let load = if LOAD {
            self.params.load_torque(m.theta_s)
        } else {
            0.0
        };
        let q = b * m.omega_s + spring - load + rc_over_am * m0;
        let omega_s = if !BENT {
            // A straight sheath (φ = 0): no Coulomb friction at all; the
            // set-valued step reduces to this, to the bit (0 at q = 0).
            if q == 0.0 {
                0.0
            } else {
                q * inv_d
            }
        } else {
            self.rate_under_friction(q, inv_d, m.tau_c, m.omega_s)
        };
        let omega_m = (m0 + rho * c * omega_s) * inv_am;
        Motion {
            tau_c: spring + c * (rho * omega_m - omega_s),
            omega_m,
            omega_s,
            theta_m: m.theta_m + dt * omega_m,
            theta_s: m.theta_s + dt * omega_s,
        }
    }

    /// `count` sub-steps, the state held in locals (registers) throughout.
    #[inline(never)]
    fn substeps<const LOAD: bool, const BENT: bool>(&mut self, tau_nm: f64, dt: f64, count: usize) {
        let mut m = Motion {
            theta_m: self.theta_m,
            omega_m: self.omega_m,
            theta_s: self.theta_s,
            omega_s: self.omega_s,
            tau_c: self.tau_c,
        };
        for _ in 0..count {
            m = self.substep::<LOAD, BENT>(m, tau_nm, dt);
        }
        self.theta_m = m.theta_m;
        self.omega_m = m.omega_m;
        self.theta_s = m.theta_s;
        self.omega_s = m.omega_s;
        self.tau_c = m.tau_c;
    }
}

/// The state a sub-step moves on.
#[derive(Clone, Copy, Debug)]
struct Motion {
    theta_m: f64,
    omega_m: f64,
    theta_s: f64,
    omega_s: f64,
    tau_c: f64,
}

impl Plant for TwoMass {
    fn step(&mut self, tau_nm: f64, dt: f64) {
        self.step_many(tau_nm, dt, 1);
    }

    /// One period: the table is checked once, not at every sub-step, and
    /// the loop is the one compiled for the run's load and sheath.
    fn step_many(&mut self, tau_nm: f64, dt: f64, count: usize) {
        self.prepare(dt);
        let load = self.params.load_kg != 0.0;
        let bent = !(self.coulomb_base_nm == 0.0 && self.coulomb_share == 0.0);
        match (load, bent) {
            (false, false) => self.substeps::<false, false>(tau_nm, dt, count),
            (false, true) => self.substeps::<false, true>(tau_nm, dt, count),
            (true, false) => self.substeps::<true, false>(tau_nm, dt, count),
            (true, true) => self.substeps::<true, true>(tau_nm, dt, count),
        }
    }

    fn angle_rad(&self) -> f64 {
        self.theta_s
    }

    fn velocity_rad_s(&self) -> f64 {
        self.omega_s
    }

    fn motor_angle_rad(&self) -> f64 {
        self.theta_m
    }

    fn motor_velocity_rad_s(&self) -> f64 {
        self.omega_m
    }

    fn step_position(&mut self, theta_m_rad: f64, dt: f64) -> f64 {
        let rho = self.rho;
        let omega_m = (theta_m_rad - self.theta_m) / dt;
        // The motor side is prescribed; the secondary is implicit as in `step`.
        let (spring, state) = self.cable(rho * theta_m_rad - self.theta_s, self.tau_c);
        self.prepare(dt);
        let Coefficients {
            c,
            b,
            inv_d_position,
            ..
        } = self.table.sets[state as usize];
        let p = &self.params;
        let q = b * self.omega_s + spring + c * rho * omega_m - p.load_torque(self.theta_s);
        let omega_s = self.rate_under_friction(q, inv_d_position, self.tau_c, self.omega_s);
        self.tau_c = spring + c * (rho * omega_m - omega_s);
        let tau = p.im_kgm2 * (omega_m - self.omega_m) / dt + rho * self.tau_c;
        self.theta_m = theta_m_rad;
        self.omega_m = omega_m;
        self.omega_s = omega_s;
        self.theta_s += dt * omega_s;
        tau
    }
}
