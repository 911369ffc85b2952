//! A first-order thermal model of the motor winding.

/// `dT/dt = (P · R_th − (T − T_amb)) / τ`, with the copper loss
/// `P = 1.5 · R_phase · iq²`. The constants are assumptions, chosen so that
/// the nominal 1.6 A warms the motor by about 11 K and a stall current warms
/// it quickly: R_phase = 0.7 Ω (half the 1.4 Ω phase-to-phase figure of the
/// MG4005 table), R_th = 4 K/W, τ = 300 s. Temperature is what the motor
/// reports, 1 °C/LSB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Thermal {
    ambient_c: f64,
    temperature_c: f64,
}

const R_PHASE_OHM: f64 = 0.7;
const R_THERMAL_K_PER_W: f64 = 4.0;
const TAU_SECS: f64 = 300.0;

impl Thermal {
    pub(super) fn new(ambient_c: f64) -> Self {
        let ambient_c = if ambient_c.is_finite() {
            ambient_c
        } else {
            30.0
        };
        Self {
            ambient_c,
            temperature_c: ambient_c,
        }
    }

    pub(super) fn temperature_c(&self) -> f64 {
        self.temperature_c
    }

    /// The winding loss at `iq_a`, W.
    pub(super) fn copper_loss_w(&self, iq_a: f64) -> f64 {
        1.5 * R_PHASE_OHM * iq_a * iq_a
    }

    /// Advances `dt_secs` at the current `iq_a` (explicit Euler; dt ≪ τ).
    pub(super) fn step(&mut self, iq_a: f64, dt_secs: f64) {
        let rise = self.copper_loss_w(iq_a) * R_THERMAL_K_PER_W;
        self.temperature_c += dt_secs * (rise - (self.temperature_c - self.ambient_c)) / TAU_SECS;
    }
}
