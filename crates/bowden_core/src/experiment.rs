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
    /// The identification program: from 0 to −A at v/4, then −A → +A → −A
    /// at v/4, v/2 and v (constant-velocity plateaus, each reached and left
    /// at ±10 v per s²), back to 0 at v/4, then θd = (A/4) sin of an
    /// exponential chirp from 0.5 to 4 Hz over 4 s, then 0.
    Ident {
        /// A, rad.
        amp_rad: f64,
        /// v, rad/s.
        vmax_rad_s: f64,
    },
}

/// The identification chirp's band and length.
pub const IDENT_CHIRP: (f64, f64, f64) = (0.5, 4.0, 4.0);

/// The time to reach a plateau's speed, s (and to leave it).
const IDENT_RAMP_S: f64 = 0.1;

/// One move of the identification program: from `from` to `to` (rad) at
/// the plateau speed `speed` (rad/s).
#[derive(Clone, Copy)]
struct Move {
    from: f64,
    to: f64,
    speed: f64,
}

impl Move {
    /// Its duration: the plateau plus one ramp time (trapezoid), or a
    /// triangle when the move is too short for the plateau.
    fn duration(&self) -> f64 {
        let d = libm::fabs(self.to - self.from);
        let ramp_d = self.speed * IDENT_RAMP_S;
        if d >= ramp_d {
            d / self.speed + IDENT_RAMP_S
        } else {
            2.0 * crate::math::sqrt(d * IDENT_RAMP_S / self.speed)
        }
    }

    /// Position, velocity and acceleration at `t` into the move.
    fn at(&self, t: f64) -> Reference {
        let d = libm::fabs(self.to - self.from);
        let dir = if self.to >= self.from { 1.0 } else { -1.0 };
        let total = self.duration();
        // Accelerate at a over t_a, cruise at the peak speed, brake at a.
        let a = self.speed / IDENT_RAMP_S;
        let t_a = libm::fmin(IDENT_RAMP_S, total / 2.0);
        let peak = a * t_a;
        let t = t.clamp(0.0, total);
        let (pos, vel, acc) = if t < t_a {
            (0.5 * a * t * t, a * t, a)
        } else if t <= total - t_a {
            (0.5 * a * t_a * t_a + peak * (t - t_a), peak, 0.0)
        } else {
            let r = total - t;
            (d - 0.5 * a * r * r, a * r, -a)
        };
        Reference {
            pos_rad: self.from + dir * pos,
            vel_rad_s: dir * vel,
            acc_rad_s2: dir * acc,
        }
    }
}

/// The moves of the identification program, in order.
fn ident_moves(amp: f64, v: f64) -> [Move; 8] {
    let m = |from, to, speed| Move { from, to, speed };
    [
        m(0.0, -amp, v / 4.0),
        m(-amp, amp, v / 4.0),
        m(amp, -amp, v / 4.0),
        m(-amp, amp, v / 2.0),
        m(amp, -amp, v / 2.0),
        m(-amp, amp, v),
        m(amp, -amp, v),
        m(-amp, 0.0, v / 4.0),
    ]
}

/// How long the identification program runs, s: its moves and its chirp.
pub fn ident_duration_s(amp_rad: f64, vmax_rad_s: f64) -> f64 {
    ident_moves(amp_rad, vmax_rad_s)
        .iter()
        .map(Move::duration)
        .sum::<f64>()
        + IDENT_CHIRP.2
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
            ExperimentKind::Ident => Self::Ident {
                amp_rad: deg_to_rad(s.ident_amp_deg),
                vmax_rad_s: deg_to_rad(s.ident_vmax_deg_s),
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
            } => chirp_reference(amp_rad, f0_hz, f1_hz, dur_s, t),
            Self::Ident {
                amp_rad,
                vmax_rad_s,
            } => {
                let mut t0 = 0.0;
                for m in ident_moves(amp_rad, vmax_rad_s) {
                    let d = m.duration();
                    if t < t0 + d {
                        return m.at(t - t0);
                    }
                    t0 += d;
                }
                let (f0, f1, dur) = IDENT_CHIRP;
                let tc = t - t0;
                if tc >= dur {
                    return Reference::default();
                }
                chirp_reference(amp_rad / 4.0, f0, f1, dur, tc)
            }
        }
    }

    /// The position of the sweep's command at `t`, rad: the
    /// [`reference`](Self::reference)'s `pos_rad`, bit for bit, without the
    /// velocity and acceleration (a `cos`) that the motor's position mode
    /// never reads. The sweep asks for it at every plant sub-step.
    ///
    /// ```
    /// use bowden_core::experiment::Experiment;
    /// let e = Experiment::Sweep { amp_rad: 0.03, f0_hz: 0.5, f1_hz: 2.0, dur_s: 4.0 };
    /// assert_eq!(e.sweep_position(1.3), e.reference(1.3).pos_rad);
    /// ```
    #[inline]
    pub fn sweep_position(&self, t: f64) -> f64 {
        match *self {
            Self::Sweep {
                amp_rad,
                f0_hz,
                f1_hz,
                dur_s,
            } => amp_rad * libm::sin(chirp(f0_hz, f1_hz, dur_s, t).0),
            _ => self.reference(t).pos_rad,
        }
    }

    /// True for the sweep, where the motor's own position loop drives.
    pub fn is_open_loop(&self) -> bool {
        matches!(self, Self::Sweep { .. })
    }
}

/// The reference of a chirp of amplitude `amp_rad` ([`chirp`]'s phase and
/// frequency), with the derivatives of a sine at that frequency.
fn chirp_reference(amp_rad: f64, f0_hz: f64, f1_hz: f64, dur_s: f64, t: f64) -> Reference {
    let (phase, freq) = chirp(f0_hz, f1_hz, dur_s, t);
    let w = 2.0 * core::f64::consts::PI * freq;
    let (s, c) = (libm::sin(phase), libm::cos(phase));
    Reference {
        pos_rad: amp_rad * s,
        vel_rad_s: amp_rad * w * c,
        acc_rad_s2: -amp_rad * w * w * s,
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
