//! The motor's constants, and the conversions between the protocol's
//! rotor-side integers and SI at the output shaft.

use core::f64::consts::PI;

use super::{IqControl, MultiTurnAngle};

/// The constants of an LK MG motor with a gearbox. Output torque is
/// `iq_A · kt_nm_per_a · gear_ratio`; angles and speeds on the wire are the
/// rotor's and are divided by `gear_ratio`.
///
/// ```
/// use bowden_rig::lk::MotorModel;
/// let m = MotorModel::MG4005E_I10;
/// // 1 N·m at the output is 1 / (33/2048 A · 0.06 N·m/A · 10) ≈ 103 counts.
/// assert_eq!(m.iq_control_for_torque(1.0).get(), 103);
/// assert_eq!(m.iq_control_for_torque(1e9).get(), 2048); // clamped to full scale
/// assert_eq!(m.iq_control_for_torque(f64::NAN).get(), 0);
/// // 360 dps at the rotor is 36 °/s at the output.
/// assert!((m.output_velocity_rad_s(360) - 36f64.to_radians()).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorModel {
    /// Gearbox reduction N. MG4005E-i10: 10.
    pub gear_ratio: f64,
    /// Torque constant at the rotor, N·m/A. MG4005: 0.06 (datasheet figure;
    /// `Alliance-Algorithm/RMCS` `lk_motor.hpp` uses the same).
    pub kt_nm_per_a: f64,
    /// Encoder resolution, bits per rotor turn (14, 15 or 16; 16 on the
    /// MG4005E-i10 per `RMCS`).
    pub encoder_bits: u32,
    /// Amperes per LSB of iqControl and of the replies' iq. MG: 33 A / 2048
    /// = 66/4096 A (V2.36 §3 and §10 agree).
    pub iq_amps_per_lsb: f64,
    /// The output torque the motor can give, N·m. MG4005: 2.5 (stall torque,
    /// reseller datasheet).
    pub peak_torque_nm: f64,
}

impl Default for MotorModel {
    /// [`MotorModel::MG4005E_I10`].
    fn default() -> Self {
        Self::MG4005E_I10
    }
}

impl MotorModel {
    /// The rig's motor: LK MG4005E-i10 (v2), 10:1, 16-bit encoder.
    pub const MG4005E_I10: Self = Self {
        gear_ratio: 10.0,
        kt_nm_per_a: 0.06,
        encoder_bits: 16,
        iq_amps_per_lsb: 33.0 / 2048.0,
        peak_torque_nm: 2.5,
    };

    /// Output torque per ampere of iq, N·m/A: Kt · N.
    pub fn output_nm_per_a(&self) -> f64 {
        self.kt_nm_per_a * self.gear_ratio
    }

    /// Output torque per LSB of iq, N·m.
    pub fn nm_per_lsb(&self) -> f64 {
        self.iq_amps_per_lsb * self.output_nm_per_a()
    }

    /// The iqControl nearest to the output torque `tau_nm`, clamped to the
    /// protocol's ±2048; a non-finite torque gives 0.
    pub fn iq_control_for_torque(&self, tau_nm: f64) -> IqControl {
        if !tau_nm.is_finite() {
            return IqControl::default();
        }
        let counts = libm::round(tau_nm / self.nm_per_lsb());
        // The float-to-int cast saturates; the clamp then bounds it to ±2048.
        IqControl::saturating(counts as i32)
    }

    /// The output torque of an iq of `iq_raw` LSB, N·m.
    pub fn torque_nm(&self, iq_raw: i16) -> f64 {
        f64::from(iq_raw) * self.nm_per_lsb()
    }

    /// The current of an iq of `iq_raw` LSB, A.
    pub fn iq_a(&self, iq_raw: i16) -> f64 {
        f64::from(iq_raw) * self.iq_amps_per_lsb
    }

    /// The output speed of a rotor speed of `speed_dps` (1 dps/LSB), rad/s.
    pub fn output_velocity_rad_s(&self, speed_dps: i16) -> f64 {
        f64::from(speed_dps) * (PI / 180.0) / self.gear_ratio
    }

    /// The rotor speed word for an output speed, dps, rounded and saturated.
    pub fn rotor_speed_dps(&self, omega_rad_s: f64) -> i16 {
        if !omega_rad_s.is_finite() {
            return 0;
        }
        // The cast saturates at the i16 range.
        libm::round(omega_rad_s * self.gear_ratio * (180.0 / PI)) as i16
    }

    /// Encoder counts per rotor turn, 2^bits.
    pub fn counts_per_turn(&self) -> f64 {
        libm::ldexp(1.0, self.encoder_bits.min(31) as i32)
    }

    /// The output angle of `rotor_counts` unwrapped encoder counts, rad.
    pub fn output_angle_rad(&self, rotor_counts: i64) -> f64 {
        // i64 → f64 is exact below 2^53 counts (10^11 rotor turns).
        rotor_counts as f64 / self.counts_per_turn() * (2.0 * PI) / self.gear_ratio
    }

    /// The output angle of a 0x92 multi-turn rotor angle, rad.
    pub fn output_angle_from_multi_turn(&self, angle: MultiTurnAngle) -> f64 {
        angle.centideg() as f64 * 0.01 * (PI / 180.0) / self.gear_ratio
    }
}
