//! The data behind the paper's figures: Figs. 2, 3, 4, 6 and 11.
//!
//! Each figure is a [`Figure`]: named columns of equal length, ready for a
//! plot or a CSV. Long-form figures (several curves) carry a `curve` column.

use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use core::fmt::Write;

use crate::controller::{Twisting, TwistingGains};
use crate::math::{deg_to_rad, rad_to_deg, sig_pow, sign};
use crate::metrics::Metrics;
use crate::plant::friction::{disturbance_w, effective_inertia};
use crate::scenario::{ExperimentKind, Scenario};
use crate::sim::{self, run};

/// One column of a figure.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Series {
    /// Column name, with its unit as a suffix (`phi_deg`).
    pub name: String,
    /// The values.
    pub values: Vec<f64>,
}

/// A figure's data.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Figure {
    /// `fig2`, `fig3`, …
    pub name: &'static str,
    /// What it shows, with the paper's caption in short.
    pub title: String,
    /// The columns, all of one length.
    pub columns: Vec<Series>,
}

impl Figure {
    /// The figure as CSV: a header row and one row per sample.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let names: Vec<&str> = self.columns.iter().map(|c| c.name.as_str()).collect();
        out.push_str(&names.join(","));
        out.push('\n');
        let rows = self.columns.first().map_or(0, |c| c.values.len());
        for i in 0..rows {
            for (j, c) in self.columns.iter().enumerate() {
                if j > 0 {
                    out.push(',');
                }
                write!(out, "{}", c.values.get(i).copied().unwrap_or(f64::NAN)).ok();
            }
            out.push('\n');
        }
        out
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.values.as_slice())
    }
}

/// The names `bowden figure` accepts.
pub const FIGURES: [&str; 5] = ["fig2", "fig3", "fig4", "fig6", "fig11"];

/// The figure called `name`, at the scenario's plant parameters where it has
/// any; `None` for an unknown name.
pub fn figure(name: &str, base: &Scenario) -> Option<Figure> {
    Some(match name {
        "fig2" => fig2(base),
        "fig3" => fig3(),
        "fig4" => fig4(),
        "fig6" => fig6(base),
        "fig11" => fig11(base).0,
        _ => return None,
    })
}

/// The friction coefficients of Fig. 2.
pub const FIG2_MU: [f64; 4] = [0.05, 0.1, 0.15, 0.2];

/// Fig. 2: the disturbance |w| = F0 (e^{μφ} − 1) r_m / I(φ, μ) against φ
/// from 0° to 360° for several μ, viscous term neglected, rad/s².
pub fn fig2(base: &Scenario) -> Figure {
    let phis: Vec<f64> = (0..=72).map(|i| f64::from(i) * 5.0).collect();
    let mut columns = vec![Series {
        name: "phi_deg".into(),
        values: phis.clone(),
    }];
    for mu in FIG2_MU {
        let values = phis
            .iter()
            .map(|&p| {
                let phi = deg_to_rad(p);
                let inertia =
                    effective_inertia(base.im_kgm2, base.is_kgm2, base.rm_m, base.rs_m, mu, phi);
                disturbance_w(base.f0_n, mu, phi, base.rm_m, inertia)
            })
            .collect();
        columns.push(Series {
            name: format!("w_mu_{mu}_rad_s2"),
            values,
        });
    }
    Figure {
        name: "fig2",
        title: format!(
            "Disturbance |w| against the bending angle φ for several μ, F0 = {} N (viscous term neglected)",
            base.f0_n
        ),
        columns,
    }
}

/// The point of Fig. 2 that `base` itself sits on: its φ (deg) and its
/// |w| (rad/s²) at its own μ, by the same formula as the curves.
pub fn fig2_marker(base: &Scenario) -> (f64, f64) {
    let phi = deg_to_rad(base.phi_deg);
    let inertia = effective_inertia(
        base.im_kgm2,
        base.is_kgm2,
        base.rm_m,
        base.rs_m,
        base.mu,
        phi,
    );
    (
        base.phi_deg,
        disturbance_w(base.f0_n, base.mu, phi, base.rm_m, inertia),
    )
}

/// Initial conditions on the unit circle, for the phase portraits.
fn circle(n: usize, radius: f64) -> impl Iterator<Item = (f64, f64)> {
    (0..n).map(move |i| {
        let a = 2.0 * core::f64::consts::PI * i as f64 / n as f64;
        (radius * libm::cos(a), radius * libm::sin(a))
    })
}

/// Integrates `f` from each start for `dur` s at `dt`, recording every
/// `every`-th step, as a long-form figure `curve, t_s, <x>, <y>`.
fn portrait(
    name: &'static str,
    title: String,
    labels: [&str; 2],
    starts: impl Iterator<Item = (f64, f64)>,
    dur: f64,
    f: impl Fn(f64, f64) -> (f64, f64),
) -> Figure {
    let dt = 1e-4;
    let every = 50;
    let steps = libm::round(dur / dt) as usize;
    let (mut curve, mut t, mut xs, mut ys) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (c, (x0, y0)) in starts.enumerate() {
        let (mut x, mut y) = (x0, y0);
        for k in 0..=steps {
            if k % every == 0 {
                curve.push(c as f64);
                t.push(k as f64 * dt);
                xs.push(x);
                ys.push(y);
            }
            // Semi-implicit Euler: position from the new rate.
            let (_, dy) = f(x, y);
            y += dt * dy;
            let (dx, _) = f(x, y);
            x += dt * dx;
        }
    }
    let series = |n: &str, v| Series {
        name: n.into(),
        values: v,
    };
    Figure {
        name,
        title,
        columns: vec![
            series("curve", curve),
            series("t_s", t),
            series(labels[0], xs),
            series(labels[1], ys),
        ],
    }
}

/// Fig. 3: phase portrait of the double integrator under (13) with λ1 = 1,
/// λ2 = 2, α = 0.5, from 8 starts on the unit circle.
pub fn fig3() -> Figure {
    let law = Twisting::new(TwistingGains {
        lambda1: 1.0,
        lambda2: 2.0,
        alpha: 0.5,
    });
    portrait(
        "fig3",
        "Phase portrait of the double integrator under (13), λ1 = 1, λ2 = 2, α = 0.5".into(),
        ["x1", "x2"],
        circle(8, 1.0),
        12.0,
        |x1, x2| (x2, law.u(x2, x1)),
    )
}

/// Fig. 4: phase portrait of the observation error system (17) with w = 0,
/// k1 = k2 = k3 = 0.1, k4 = 1, ε = 0.5, from 8 starts on the unit circle.
pub fn fig4() -> Figure {
    let (k1, k2, k3, k4, eps) = (0.1, 0.1, 0.1, 1.0, 0.5);
    portrait(
        "fig4",
        "Phase portrait of the observation error (17), k1 = k2 = k3 = 0.1, k4 = 1, ε = 0.5".into(),
        ["e1", "e2"],
        circle(8, 1.0),
        40.0,
        |e1, e2| {
            (
                e2 - k1 * sig_pow(e1, eps) - k2 * e1,
                -k3 * sign(e1) - k4 * e1,
            )
        },
    )
}

/// The bending angles of Table I and Fig. 6.
pub const PAPER_PHIS_DEG: [f64; 4] = [0.0, 90.0, 180.0, 360.0];

/// The frequencies of the Fig. 6 sweep, Hz.
pub const FIG6_FREQS_HZ: [f64; 12] = [
    0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0,
];

/// The run behind one amplitude ratio of Fig. 6: a steady sine of the
/// motor's position loop, 4 periods (2 below 0.1 Hz), at least 1 s.
pub fn amplitude_ratio_scenario(base: &Scenario, phi_deg: f64, freq_hz: f64) -> Scenario {
    let mut s = base.clone();
    s.exp = ExperimentKind::Sweep;
    s.phi_deg = phi_deg;
    s.sweep_f0_hz = freq_hz;
    s.sweep_f1_hz = freq_hz;
    let cycles = if freq_hz < 0.1 { 2.0 } else { 4.0 };
    s.dur_s = (cycles / freq_hz).max(1.0);
    // A finer control period at high frequency keeps ≥ 20 samples a period.
    s.h_ms = s.h_ms.min(50.0 / freq_hz);
    s
}

/// The frequencies at and below which Fig. 6 runs its sines at a coarser
/// plant sub-step, Hz: the 0.01–0.1 Hz runs, 380 of the 418 s simulated per
/// bend.
pub const FIG6_SLOW_HZ: f64 = 0.1;

/// How many times the link's plant sub-step Fig. 6 takes for its slow sines
/// (at most one sub-step a control period).
pub const FIG6_SLOW_SUBSTEP_FACTOR: f64 = 10.0;

/// How far, in percentage points, a Fig. 6 ratio at the coarser sub-step may
/// lie from the same ratio at the link's own sub-step (ten times finer), at
/// the defaults: tested for every bend and slow frequency
/// (`tests/fig6_coarse_step_stays_within_its_tolerance.rs`). Measured: at
/// most 0.56 points at the v=3 defaults (φ = 360°, 0.1 Hz) and 0.52 at the
/// v=2 ones (φ = 360°, 0.01 Hz). The link's own 0.1 ms sub-step is
/// itself up to 1.01 points (v=3) and 1.05 (v=2) from a 0.01 ms one on the
/// sines up to 0.2 Hz at these bends: stick-slip at the reversals makes
/// θs's peak depend on the step at this level.
pub const FIG6_TOLERANCE_PCT: f64 = 0.75;

/// The run behind one point of Fig. 6 as [`fig6`] computes it:
/// [`amplitude_ratio_scenario`], and at and below [`FIG6_SLOW_HZ`] the plant
/// sub-step [`FIG6_SLOW_SUBSTEP_FACTOR`] times the link's, whose ratios stay
/// within [`FIG6_TOLERANCE_PCT`] of the link's own sub-step at the defaults.
/// The faster sines keep the link's sub-step, bit for bit.
pub fn fig6_scenario(base: &Scenario, phi_deg: f64, freq_hz: f64) -> Scenario {
    let mut s = amplitude_ratio_scenario(base, phi_deg, freq_hz);
    if freq_hz <= FIG6_SLOW_HZ {
        s.plant_dt_ms *= FIG6_SLOW_SUBSTEP_FACTOR;
    }
    s
}

/// The amplitude ratio θs/θm in % at one frequency: the motor's position
/// loop drives a steady sine; amplitudes are half the peak-to-peak over the
/// last full period. Every run at the link's own sub-step: what the
/// calibration trains on.
pub fn amplitude_ratio_pct(base: &Scenario, phi_deg: f64, freq_hz: f64) -> f64 {
    ratio_pct_of(&amplitude_ratio_scenario(base, phi_deg, freq_hz), freq_hz)
}

/// One point of [`fig6`]: [`amplitude_ratio_pct`] on [`fig6_scenario`].
pub fn fig6_ratio_pct(base: &Scenario, phi_deg: f64, freq_hz: f64) -> f64 {
    ratio_pct_of(&fig6_scenario(base, phi_deg, freq_hz), freq_hz)
}

/// The amplitude ratio of the sweep run `s` at `freq_hz`: the spans of θs
/// and θm over the samples of the last period, from the sweep's angles
/// alone ([`sim::sweep_angles`]: the same bits as the run's).
fn ratio_pct_of(s: &Scenario, freq_hz: f64) -> f64 {
    let steps = sim::Steps::of(s);
    let h = s.h_secs();
    let t_end = steps.periods as f64 * h;
    let from = t_end - 1.0 / freq_hz;
    let (mut motor, mut secondary) = (Span::default(), Span::default());
    sim::sweep_angles(s, |t, theta_m, theta_s| {
        if t >= from {
            motor.take(theta_m);
            secondary.take(theta_s);
        }
    });
    let motor = motor.width() * s.rm_m / s.rs_m;
    if motor == 0.0 {
        return 0.0;
    }
    100.0 * secondary.width() / motor
}

/// The least and the greatest of the values taken.
struct Span {
    lo: f64,
    hi: f64,
}

impl Default for Span {
    fn default() -> Self {
        Self {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
}

impl Span {
    fn take(&mut self, v: f64) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }

    fn width(&self) -> f64 {
        self.hi - self.lo
    }
}

/// Fig. 6: the amplitude response θs/θm in % against frequency at φ = 0°,
/// 90°, 180° and 360°, each point by [`fig6_ratio_pct`]: the slow sines
/// (≤ [`FIG6_SLOW_HZ`]) at ten times the link's plant sub-step, within
/// [`FIG6_TOLERANCE_PCT`] points of the link's own at the defaults. The
/// page and `bowden figure fig6` compute this; [`fig6_at_link_substep`] is
/// every point at the link's own sub-step (the reproduction report's table).
pub fn fig6(base: &Scenario) -> Figure {
    fig6_by(base, fig6_ratio_pct)
}

/// Fig. 6 with every run at the link's own plant sub-step,
/// [`amplitude_ratio_pct`]: the calibration's computation, and the table of
/// `docs/REPRODUCTION.md`.
pub fn fig6_at_link_substep(base: &Scenario) -> Figure {
    fig6_by(base, amplitude_ratio_pct)
}

fn fig6_by(base: &Scenario, ratio: fn(&Scenario, f64, f64) -> f64) -> Figure {
    let mut columns = vec![Series {
        name: "freq_hz".into(),
        values: FIG6_FREQS_HZ.to_vec(),
    }];
    for phi in PAPER_PHIS_DEG {
        columns.push(Series {
            name: format!("ratio_phi_{phi}_pct"),
            values: FIG6_FREQS_HZ.iter().map(|&f| ratio(base, phi, f)).collect(),
        });
    }
    Figure {
        name: "fig6",
        title: format!(
            "Amplitude of θs as a percentage of θm, motor in position mode, ±{}° sines",
            base.sweep_amp_deg
        ),
        columns,
    }
}

/// One case of Fig. 11 with its metrics and the paper's mean error.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SineCase {
    /// True bending angle, deg.
    pub phi_deg: f64,
    /// Load, kg.
    pub load_kg: f64,
    /// The simulated metrics.
    pub metrics: Metrics,
    /// The paper's mean absolute error, deg (Sec. V-C).
    pub paper_mae_deg: f64,
}

/// The paper's Fig. 11 mean errors: (φ, load, mae°).
pub const FIG11_PAPER: [(f64, f64, f64); 6] = [
    (90.0, 0.0, 1.7),
    (90.0, 0.25, 2.4),
    (90.0, 0.5, 3.2),
    (180.0, 0.0, 2.0),
    (180.0, 0.25, 3.0),
    (180.0, 0.5, 4.4),
];

/// The Fig. 11 settings on top of `base`: a 1 Hz sine, φ_ref = 90°, λ1 = 6,
/// k1 = 600.
pub fn fig11_scenario(base: &Scenario, phi_deg: f64, load_kg: f64) -> Scenario {
    let mut s = base.clone();
    s.exp = ExperimentKind::Sine;
    s.freq_hz = 1.0;
    s.phi_ref_deg = 90.0;
    s.phi_ref_src = crate::scenario::PhiRefSource::Given;
    s.l1 = 6.0;
    s.k1 = 600.0;
    s.phi_deg = phi_deg;
    s.load_kg = load_kg;
    s
}

/// Fig. 11: 1 Hz sine tracking at φ = 90° and 180°, loads 0, 0.25 and
/// 0.5 kg. The figure holds θs of each case; the cases hold the metrics.
pub fn fig11(base: &Scenario) -> (Figure, Vec<SineCase>) {
    let mut columns = Vec::new();
    let mut cases = Vec::new();
    for (i, (phi, load, paper)) in FIG11_PAPER.into_iter().enumerate() {
        let s = fig11_scenario(base, phi, load);
        let traj = run(&s);
        if i == 0 {
            columns.push(Series {
                name: "t_s".into(),
                values: traj.t_s.clone(),
            });
            columns.push(Series {
                name: "ref_deg".into(),
                values: traj.ref_rad.iter().map(|v| rad_to_deg(*v)).collect(),
            });
        }
        columns.push(Series {
            name: format!("theta_s_phi_{phi}_load_{load}_deg"),
            values: traj.theta_s_rad.iter().map(|v| rad_to_deg(*v)).collect(),
        });
        cases.push(SineCase {
            phi_deg: phi,
            load_kg: load,
            metrics: Metrics::of(&traj, &s),
            paper_mae_deg: paper,
        });
    }
    let figure = Figure {
        name: "fig11",
        title: format!(
            "Tracking a 1 Hz, ±{}° sine with the twisting controller, φ_ref = 90°, λ1 = 6, k1 = 600",
            base.amp_deg
        ),
        columns,
    };
    (figure, cases)
}
