//! The references of the experiments: a step, a sine, and the sweep's chirp.

use crate::controller::Reference;
use crate::math::deg_to_rad;
use crate::scenario::{ExperimentKind, Scenario};

/// The reference generator of a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Experiment {
    /// A step to `target_rad` at t = 0.
    Step {
        /// θd, rad.
        target_rad: f64,
    },
    /// θd = A sin(ω t).
    Sine {
        /// A, rad.
        amp_rad: f64,
        /// ω, rad/s.
        omega: f64,
    },
    /// The motor's position command follows A sin(2π F(t)), with the
    /// frequency rising exponentially from f0 to f1 over the run.
    Sweep {
        /// A, rad.
        amp_rad: f64,
        /// f0, Hz.
        f0_hz: f64,
        /// f1, Hz.
        f1_hz: f64,
        /// The run's duration, s.
        dur_s: f64,
    },
}

impl Experiment {
    /// The experiment `scenario.exp` with its parameters.
    pub fn from_scenario(s: &Scenario) -> Self {
        match s.exp {
            ExperimentKind::Step => Self::Step {
                target_rad: deg_to_rad(s.ref_deg),
            },
            ExperimentKind::Sine => Self::Sine {
                amp_rad: deg_to_rad(s.amp_deg),
                omega: 2.0 * core::f64::consts::PI * s.freq_hz,
            },
            ExperimentKind::Sweep => Self::Sweep {
                amp_rad: deg_to_rad(s.sweep_amp_deg),
                f0_hz: s.sweep_f0_hz,
                f1_hz: s.sweep_f1_hz,
                dur_s: s.dur_s,
            },
        }
    }

    /// The reference at time `t`.
    pub fn reference(&self, t: f64) -> Reference {
        match *self {
            Self::Step { target_rad } => Reference {
                pos_rad: target_rad,
                ..Reference::default()
            },
            Self::Sine { amp_rad, omega } => {
                let (s, c) = (libm::sin(omega * t), libm::cos(omega * t));
                Reference {
                    pos_rad: amp_rad * s,
                    vel_rad_s: amp_rad * omega * c,
                    acc_rad_s2: -amp_rad * omega * omega * s,
                }
            }
            Self::Sweep {
                amp_rad,
                f0_hz,
                f1_hz,
                dur_s,
            } => {
                let (phase, freq) = chirp(f0_hz, f1_hz, dur_s, t);
                let w = 2.0 * core::f64::consts::PI * freq;
                let (s, c) = (libm::sin(phase), libm::cos(phase));
                Reference {
                    pos_rad: amp_rad * s,
                    vel_rad_s: amp_rad * w * c,
                    acc_rad_s2: -amp_rad * w * w * s,
                }
            }
        }
    }

    /// True for the sweep, where the motor's own position loop drives.
    pub fn is_open_loop(&self) -> bool {
        matches!(self, Self::Sweep { .. })
    }
}

/// Phase (rad) and instantaneous frequency (Hz) of an exponential chirp from
/// `f0` to `f1` over `dur` seconds.
pub fn chirp(f0_hz: f64, f1_hz: f64, dur_s: f64, t: f64) -> (f64, f64) {
    let tau = core::f64::consts::PI * 2.0;
    let ratio = f1_hz / f0_hz;
    if libm::fabs(ratio - 1.0) < 1e-12 {
        return (tau * f0_hz * t, f0_hz);
    }
    let k = libm::log(ratio) / dur_s;
    let freq = f0_hz * libm::exp(k * t);
    (tau * (freq - f0_hz) / k, freq)
}
