//! Table I: four bending angles × three controllers at the paper's
//! settings, beside the paper's numbers, with the paper's trends checked.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::figures::{fig11_scenario, PAPER_PHIS_DEG};
use crate::metrics::Metrics;
use crate::scenario::{ControllerKind, ExperimentKind, Scenario};
use crate::sim::run;

/// The controllers of Table I, in its order, with their keys.
pub const CONTROLLERS: [(ControllerKind, &str); 3] = [
    (ControllerKind::Twisting, "twisting"),
    (ControllerKind::Pid, "pid"),
    (ControllerKind::Adaptive, "adaptive"),
];

/// One row of the paper's Table I for one controller, at 0°, 90°, 180°, 360°.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PaperRow {
    /// Steady-state error, deg.
    pub sse_deg: [f64; 4],
    /// Overshoot, deg.
    pub overshoot_deg: [f64; 4],
    /// Rise time, s.
    pub rise_time_s: [f64; 4],
    /// ITAE, deg·s.
    pub itae_deg_s: [f64; 4],
    /// Joule effect, mA²·s.
    pub joule_ma2s: [f64; 4],
}

/// The paper's Table I, by controller (twisting, PID, adaptive).
// 6.28 is a measured ITAE, not an approximation of τ.
#[allow(clippy::approx_constant)]
pub const PAPER: [PaperRow; 3] = [
    PaperRow {
        sse_deg: [0.02, 0.23, 0.23, 0.23],
        overshoot_deg: [28.51, 24.46, 20.77, 1.08],
        rise_time_s: [0.10, 0.11, 0.12, 0.13],
        itae_deg_s: [3.52, 3.27, 2.84, 1.70],
        joule_ma2s: [3175.0, 3012.0, 2788.0, 1917.0],
    },
    PaperRow {
        sse_deg: [0.02, -0.21, 0.37, -1.66],
        overshoot_deg: [28.73, 26.01, 25.56, 24.60],
        rise_time_s: [0.05, 0.06, 0.06, 0.06],
        itae_deg_s: [1.22, 6.62, 6.28, 8.27],
        joule_ma2s: [20492.0, 19153.0, 20510.0, 18913.0],
    },
    PaperRow {
        sse_deg: [-0.07, 1.38, 1.51, 2.26],
        overshoot_deg: [47.75, 48.24, 47.14, 47.97],
        rise_time_s: [0.05, 0.05, 0.052, 0.054],
        itae_deg_s: [1.60, 7.30, 7.84, 11.19],
        joule_ma2s: [19000.0, 21353.0, 19857.0, 20962.0],
    },
];

/// The paper's σ (22) of the super-twisting observer and of the backward
/// difference, deg/s, at 0°, 90°, 180°, 360° (twisting runs).
pub const PAPER_SIGMA: [[f64; 4]; 2] = [
    [397.0, 166.0, 130.0, 144.0],
    [11967.0, 6205.0, 6635.0, 2611.0],
];

/// One simulated cell: a controller at a bending angle.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Cell {
    /// The controller's key.
    pub ctrl: &'static str,
    /// True bending angle, deg.
    pub phi_deg: f64,
    /// The simulated metrics.
    pub metrics: Metrics,
    /// The run's determinism digest.
    pub digest: String,
}

/// A trend the paper reports, checked on the simulation.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Trend {
    /// A stable name for the trend, for links to its reason (`tw_sse`, …).
    pub key: &'static str,
    /// The claim, in words, with where the paper makes it.
    pub claim: &'static str,
    /// Whether the simulation shows it.
    pub holds: bool,
    /// The simulated numbers behind the verdict.
    pub detail: String,
    /// Why the model misses it, with the numbers: for a verdict of "does
    /// not hold". Empty when it holds, or where nothing is known to stand in
    /// the way.
    pub reason: String,
}

/// The simulated Table I.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Table1 {
    /// 12 cells, by controller then bending angle.
    pub cells: Vec<Cell>,
    /// The paper's trends, checked.
    pub trends: Vec<Trend>,
}

/// The Table I scenario: a 60° step from `base`, with `ctrl` at `phi_deg`.
/// φ_ref stays as in `base` (0° by default): the controller does not know
/// the bending, which is the robustness the paper tests.
pub fn scenario(base: &Scenario, ctrl: ControllerKind, phi_deg: f64) -> Scenario {
    let mut s = base.clone();
    s.exp = ExperimentKind::Step;
    s.ctrl = ctrl;
    s.phi_deg = phi_deg;
    s
}

/// Runs the 12 cells of Table I on top of `base` and checks the trends.
pub fn table1(base: &Scenario) -> Table1 {
    let mut cells = Vec::with_capacity(12);
    for (ctrl, _) in CONTROLLERS {
        for phi in PAPER_PHIS_DEG {
            cells.push(cell(base, ctrl, phi));
        }
    }
    assemble(base, cells)
}

/// One cell of Table I: `ctrl` at `phi_deg` on top of `base`, run. A page
/// runs the twelve in parallel workers, then [`assemble`]s them.
pub fn cell(base: &Scenario, ctrl: ControllerKind, phi_deg: f64) -> Cell {
    let s = scenario(base, ctrl, phi_deg);
    let traj = run(&s);
    Cell {
        ctrl: CONTROLLERS
            .iter()
            .find(|(c, _)| *c == ctrl)
            .map_or("twisting", |(_, key)| key),
        phi_deg,
        metrics: Metrics::of(&traj, &s),
        digest: traj.digest_hex(),
    }
}

/// Table I from its cells, in any order, with the trends checked (which
/// runs Fig. 11's two sine cases on top of `base`). The cells are put in
/// the table's order: by controller, then bending angle.
pub fn assemble(base: &Scenario, mut cells: Vec<Cell>) -> Table1 {
    let rank = |c: &Cell| {
        let ctrl = CONTROLLERS
            .iter()
            .position(|(_, k)| *k == c.ctrl)
            .unwrap_or(usize::MAX);
        let phi = PAPER_PHIS_DEG
            .iter()
            .position(|p| *p == c.phi_deg)
            .unwrap_or(usize::MAX);
        (ctrl, phi)
    };
    cells.sort_by_key(rank);
    let trends = trends(&cells, base);
    Table1 { cells, trends }
}

impl Table1 {
    /// The cell of controller `ctrl` (its key) at column `i` (0°, 90°, 180°, 360°).
    pub fn cell(&self, ctrl: &str, i: usize) -> Option<&Cell> {
        self.cells.iter().filter(|c| c.ctrl == ctrl).nth(i)
    }
}

fn metric(cells: &[Cell], ctrl: &str, f: impl Fn(&Metrics) -> Option<f64>) -> [f64; 4] {
    let mut out = [f64::NAN; 4];
    for (slot, c) in out.iter_mut().zip(cells.iter().filter(|c| c.ctrl == ctrl)) {
        *slot = f(&c.metrics).unwrap_or(f64::NAN);
    }
    out
}

/// `lo–hi` of `v` to the degree, or one number when they round alike.
fn span(v: &[f64]) -> String {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if format!("{lo:.0}") == format!("{hi:.0}") {
        format!("{lo:.0}")
    } else {
        format!("{lo:.0}–{hi:.0}")
    }
}

fn list(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.3}")).collect();
    parts.join(", ")
}

/// The twisting law's push at rest `err_deg` off the target, N·m: the
/// position term of (13) alone, made a torque by (11) with the inertia it
/// assumes at the true bend `phi_deg`.
fn twisting_push_nm(base: &Scenario, phi_deg: f64, err_deg: f64) -> f64 {
    let mut s = base.clone();
    s.phi_deg = phi_deg;
    let nominal = crate::controller::NominalModel::from_scenario(&s);
    let err = crate::math::deg_to_rad(err_deg) * s.gain_units.per_rad();
    nominal.inertia_kgm2 * s.l2 * libm::pow(err, s.alpha / (2.0 - s.alpha))
}

/// The twisting loop at rest on its target, with no plant: what the
/// super-twisting observer and the law (18) do together, through the
/// linearisation (11), while the joint does not move.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestCycle {
    /// The rms of the observer's velocity estimate x̂2, deg/s.
    pub vel_rms_deg_s: f64,
    /// The rms of the commanded torque, N·m.
    pub tau_rms_nm: f64,
}

/// The periods [`rest_cycle`] lets the loop settle, then measures.
const REST_SETTLE: usize = 200;
const REST_MEASURE: usize = 400;

/// The twisting loop of `base` at bend `phi_deg`, fed a joint at rest on the
/// encoder count at or below the step's target (as the encoder reads it).
///
/// Whenever the joint rests, the observer's input (the law's own u under
/// `obs_input=law`, or the acceleration (10) predicts for the torque, in
/// which the inertia of (11) cancels while the torque is under its clamp)
/// and its measurement are the same whatever the plant, so this loop is the
/// whole of what the controller does: the explicit scheme's 2-cycle, made a
/// torque by I(φ_ref). Only φ through φ_ref changes the torque.
pub fn rest_cycle(base: &Scenario, phi_deg: f64) -> RestCycle {
    let mut s = scenario(base, ControllerKind::Twisting, phi_deg);
    s.noise_counts = 0.0;
    let target = crate::math::deg_to_rad(s.ref_deg);
    let y = if s.cpr > 0.0 {
        let q = 2.0 * core::f64::consts::PI / s.cpr;
        crate::math::floor(target / q) * q
    } else {
        target
    };
    let mut lp = crate::control_loop::ControlLoop::from_scenario(&s, y);
    let reference = crate::controller::Reference {
        pos_rad: target,
        ..Default::default()
    };
    let (mut v2, mut t2) = (0.0, 0.0);
    for k in 0..REST_SETTLE + REST_MEASURE {
        let out = lp.step(y, reference);
        if k >= REST_SETTLE {
            let v = crate::math::rad_to_deg(out.vel_hat_rad_s);
            v2 += v * v;
            t2 += out.tau_nm * out.tau_nm;
        }
    }
    let n = REST_MEASURE as f64;
    RestCycle {
        vel_rms_deg_s: crate::math::sqrt(v2 / n),
        tau_rms_nm: crate::math::sqrt(t2 / n),
    }
}

/// Why the model can miss a trend: the physical argument, with the numbers
/// of `base` and of the paper.
fn reason(key: &str, base: &Scenario, cells: &[Cell]) -> String {
    let amps_per_nm = 1.0 / (base.kt_nm_per_a * base.gear);
    match key {
        "sigma" => {
            let q_deg = 360.0 / if base.cpr > 0.0 { base.cpr } else { 8192.0 };
            let per_count = crate::math::sqrt(6.0) * q_deg / base.h_secs();
            // Late or dropped samples: a difference spans at most 2h, so
            // |BD| ≤ 2v + q/h and σ(ΔBD) ≤ max|ΔBD| ≤ 4v + 2q/h, v the
            // joint's speed. The speed each of the paper's values needs,
            // against the motor's nominal 253 rpm through the pulleys.
            let need = |sigma: f64| (sigma - 2.0 * q_deg / base.h_secs()) / 4.0;
            let nominal_deg_s = 253.0 * 360.0 / 60.0 * base.rm_m / base.rs_m;
            let obs_sigma = metric(cells, "twisting", |m| Some(m.sigma_obs_deg_s));
            format!(
                "The paper's backward-difference σ is 2,611–11,967 deg/s. With a {}-count encoder read every {} ms, white noise of n counts gives σ = √6·n·{:.1} = {:.1}·n deg/s, so the paper's values need {:.0}–{:.0} counts ({:.1}–{:.1}°) of noise on every sample, which no working encoder gives. Nor can timing: a sample taken late, or dropped and repeated, makes a difference span at most 2h, so the backward difference moves by at most 4v + 2q/h between samples at joint speed v, and σ, the spread of those moves, is no larger. The paper's values need v = {:.0}–{:.0} deg/s on every sample of the {} s, reversing each time (the motor's nominal 253 rpm is {:.0} deg/s at the joint), where its twisting joint rises in 0.10–0.13 s and then holds within 0.23° of the target (Table I); the calibrated jitter ({} ms) adds tens of deg/s. The observer's own σ, 130–400 deg/s in the paper, is the explicit scheme's 2-cycle, which the model reproduces ({} deg/s for twisting here).",
                base.cpr,
                base.h_ms,
                q_deg / base.h_secs(),
                per_count,
                2611.0 / per_count,
                11967.0 / per_count,
                2611.0 / per_count * q_deg,
                11967.0 / per_count * q_deg,
                need(2611.0),
                need(11967.0),
                base.dur_s,
                nominal_deg_s,
                base.jitter_ms,
                span(&obs_sigma)
            )
        }
        "joule" => {
            let amps = crate::math::sqrt(PAPER[1].joule_ma2s[0] * 1e-3 / base.dur_s);
            let dither = amps / amps_per_nm;
            // Where the twisting law's push falls to the dither's level: its
            // position term grows as e^{α/(2−α)}.
            let stall = |phi| {
                let push = twisting_push_nm(base, phi, 0.23);
                0.23 * libm::pow(dither / push, (2.0 - base.alpha) / base.alpha)
            };
            format!(
                "The paper's PID draws 18,913–20,510 A²·ms (its Joule row read as Σi²·Δt with Δt in ms) at every bend: {amps:.1} A rms over {} s, {dither:.1} N·m, all run long. Only a derivative acting on noise at rest makes a PID do that. A friction that holds a PID dithering by ±{dither:.1} N·m 0.21–1.66° off would stop the twisting law where its push falls below {dither:.1} N·m, about {:.0}° short of the target at 90° and {:.0}° at 360° (its push 0.23° off is only {:.2}–{:.2} N·m), not 0.23° off as the paper's twisting ends. One plant cannot give both; the calibration keeps the errors, so its PID draws less current than the paper's.",
                base.dur_s,
                stall(90.0),
                stall(360.0),
                twisting_push_nm(base, 90.0, 0.23),
                twisting_push_nm(base, 360.0, 0.23)
            )
        }
        "tw_joule_360" => {
            let c0 = rest_cycle(base, 0.0);
            let c360 = rest_cycle(base, 360.0);
            let per_s = |c: &RestCycle| {
                let amps = c.tau_rms_nm * amps_per_nm;
                amps * amps * 1e3
            };
            let last2 = 2.0 * per_s(&c360);
            // The paper's twisting Joule at 0° and 360°, A²·ms.
            let [paper0, .., paper360] = PAPER[0].joule_ma2s;
            let tw_j = metric(cells, "twisting", |m| Some(m.joule_ma2s * 1e-3));
            let tw_itae = metric(cells, "twisting", |m| Some(m.itae_deg_s));
            let sigma = metric(cells, "twisting", |m| Some(m.sigma_obs_deg_s));
            let mut at360 = crate::plant::PlantParams::from_scenario(base);
            at360.phi_rad = crate::math::deg_to_rad(360.0);
            if last2 <= paper0 {
                return format!(
                    "Under these settings the twisting loop at rest is quiet (x̂2 = {:.0} °/s rms, {:.0} A²·ms over the last 2 s at 360°), so its cycle does not rule the trend out. The twisting draws {} A²·ms at 0/90/180/360°: a shortfall of these settings. Under the defaults, whose explicit observer cycles as the paper's σ row shows, the cycle alone rules out the paper's 360° cell (`bowden table1`).",
                    c360.vel_rms_deg_s,
                    last2,
                    list(&tw_j)
                );
            }
            format!(
                "While the joint rests, the twisting law and its observer form a loop the plant does not enter: the observer is given the acceleration the law asked for (under either `obs_input`), and the reading does not move. Its cycle is the explicit scheme's, x̂2 = {:.0} °/s rms (the σ row's 2-cycle: {} deg/s here, 130–166 in the paper at 90–360°), and (11) makes it a torque through the inertia it assumes, I(φ_ref), which grows as e^(μ_ref φ_ref) with φ_ref = φ as Table I reads: {:.2} N·m rms at 0°, {:.2} N·m rms at 360°. At 360° that alone draws {:.0} A²·ms a second, {:.0} A²·ms over the run's last 2 s (the Joule row read as Σi²·Δt in ms, as for the Joule trend): more than the paper's whole twisting run at 360° ({:.0}), and more than at 0° ({:.0}). So the paper's 40 % drop cannot come from its own loop: for a 360° run drawing {:.0} to be 40 % below the 0° run, that run must draw {:.0} A²·ms, {:.1}× the paper's 0° cell, and even \"least at 360°\" needs the 0° run to draw {:.2}× the paper's. The model's 0° run rings longer than the paper's (ITAE {:.2} against 3.52 deg·s) and draws {:.0}; its 360° run draws {:.0}, the rise against {:.2} N·m of friction and then the cycle. With φ_ref held at 0° the cycle does not grow with the bend and the trend can hold (`bowden calibrate --trend-rows --link 'v=1&phi_ref_src=given&pid_units=lk&ad_lambda=55&obs_input=law&load_comp=none'` holds it at 7 of seeds 1–8), but that is not how Table I's runs are linearised.",
                c360.vel_rms_deg_s,
                span(&sigma),
                c0.tau_rms_nm,
                c360.tau_rms_nm,
                per_s(&c360),
                last2,
                paper360,
                paper0,
                last2,
                last2 / 0.6,
                last2 / 0.6 / paper0,
                last2 / paper0,
                tw_itae[0],
                tw_j[0],
                tw_j[3],
                at360.static_coulomb_nm(),
            )
        }
        "tw_itae_54" => {
            let tw = metric(cells, "twisting", |m| Some(m.itae_deg_s));
            let pid = metric(cells, "pid", |m| Some(m.itae_deg_s));
            format!(
                "A shortfall of the fit, not an impossibility: the calibrated PID degrades with φ (ITAE ×{:.1} from 0° to 360°, the paper's ×6.8) and twisting beats it at every bend, but by {:.0} % at 180° and {:.0} % at 360°, where the paper reports over 54 % at both.",
                pid[3] / pid[0],
                100.0 * (1.0 - tw[2] / pid[2]),
                100.0 * (1.0 - tw[3] / pid[3])
            )
        }
        "fig11" => format!(
            "A held-out prediction that misses: the calibrated friction ({} of the pretension rubbing, {} N·m in the bearings) biases the observer's velocity estimate at Fig. 11's lower k1 = 600, and the sine's peaks fall short. Fig. 11 is not fitted; this is what the Table I calibration predicts for it.",
            base.pre_friction, base.coulomb0_nm
        ),
        "tw_beats_ad_joule" => "The adaptive stand-in is not the paper's [9], which is not identified: on the calibrated plant it holds the joint against the same friction as the twisting law and draws about the same current at 360°. The paper's adaptive law draws about 21,000 A²·ms at every bend, the noise-driven level of its PID (see the Joule trend).".into(),
        _ => String::new(),
    }
}

/// The trends' thresholds, shared with the calibration's trend rows
/// ([`crate::calibrate::trend_rows`]) so the two cannot drift apart.
pub mod threshold {
    /// Twisting's |steady-state error| stays under this, deg (0.4 % of the
    /// 60° step).
    pub const TW_SSE_DEG: f64 = 0.24;
    /// PID's |sse| and ITAE at 360° are at least this many times those at 0°.
    pub const PID_GROWTH: f64 = 3.0;
    /// Twisting's ITAE over PID's at 180° and 360° stays under this (over
    /// 54 % below).
    pub const TW_OVER_PID_ITAE: f64 = 0.46;
    /// Twisting's rise time at 360° is at least this many times that at 0°.
    pub const TW_RISE_GROWTH: f64 = 1.1;
}

fn trends(cells: &[Cell], base: &Scenario) -> Vec<Trend> {
    let mut out = Vec::new();
    let mut push = |key: &'static str, claim, holds, detail| {
        out.push(Trend {
            key,
            claim,
            holds,
            detail,
            reason: if holds {
                String::new()
            } else {
                reason(key, base, cells)
            },
        });
    };
    let tw_sse = metric(cells, "twisting", |m| m.sse_deg.map(libm::fabs));
    push(
        "tw_sse",
        "Twisting holds its accuracy: |steady-state error| under 0.4 % of the step (0.24°) at every φ (Sec. V-C, VI)",
        tw_sse.iter().all(|e| *e < threshold::TW_SSE_DEG),
        format!("|sse| at 0/90/180/360°: {} deg", list(&tw_sse)),
    );
    let pid_sse = metric(cells, "pid", |m| m.sse_deg.map(libm::fabs));
    push(
        "pid_sse",
        "PID's |steady-state error| grows with φ: at 360° at least 3× that at 0° (Sec. V-C: 83×)",
        pid_sse[3] >= threshold::PID_GROWTH * pid_sse[0],
        format!("|sse| at 0/90/180/360°: {} deg", list(&pid_sse)),
    );
    let tw_itae = metric(cells, "twisting", |m| Some(m.itae_deg_s));
    let pid_itae = metric(cells, "pid", |m| Some(m.itae_deg_s));
    push(
        "pid_itae",
        "PID's ITAE grows with φ: at 360° at least 3× that at 0° (Sec. V-C: over six times)",
        pid_itae[3] >= threshold::PID_GROWTH * pid_itae[0],
        format!("PID ITAE at 0/90/180/360°: {} deg·s", list(&pid_itae)),
    );
    push(
        "tw_beats_pid",
        "Twisting's ITAE is below PID's at 90°, 180° and 360° (Table I)",
        (1..4).all(|i| tw_itae[i] < pid_itae[i]),
        format!(
            "ITAE twisting {}, PID {} deg·s",
            list(&tw_itae),
            list(&pid_itae)
        ),
    );
    let reduction: Vec<f64> = (2..4).map(|i| 1.0 - tw_itae[i] / pid_itae[i]).collect();
    push(
        "tw_itae_54",
        "At 180° and 360° twisting's ITAE is over 54 % below PID's (Sec. VI)",
        reduction
            .iter()
            .all(|r| *r > 1.0 - threshold::TW_OVER_PID_ITAE),
        format!("reduction at 180/360°: {}", list(&reduction)),
    );
    push(
        "pid_beats_tw_0",
        "At 0° PID's ITAE is below twisting's (Sec. V-C: nearly three times lower)",
        pid_itae[0] < tw_itae[0],
        format!(
            "ITAE at 0°: PID {:.3}, twisting {:.3} deg·s",
            pid_itae[0], tw_itae[0]
        ),
    );
    push(
        "tw_itae_0",
        "Twisting's ITAE is highest at 0°, where it oscillates most (Sec. V-C)",
        (1..4).all(|i| tw_itae[i] < tw_itae[0]),
        format!("twisting ITAE at 0/90/180/360°: {} deg·s", list(&tw_itae)),
    );
    let tw_os = metric(cells, "twisting", |m| m.overshoot_deg);
    push(
        "tw_os",
        "The twisting overshoot falls as φ grows (Table I: by 96 % at 360°)",
        tw_os.windows(2).all(|w| w[1] < w[0]),
        format!("overshoot at 0/90/180/360°: {} deg", list(&tw_os)),
    );
    let tw_rise = metric(cells, "twisting", |m| m.rise_time_s);
    let pid_rise = metric(cells, "pid", |m| m.rise_time_s);
    let ad_rise = metric(cells, "adaptive", |m| m.rise_time_s);
    push(
        "tw_rise",
        "The twisting rise time grows with φ: at 360° at least 10 % longer than at 0° (Sec. V-C: 23 %)",
        tw_rise[3] >= threshold::TW_RISE_GROWTH * tw_rise[0],
        format!("twisting rise at 0/90/180/360°: {} s", list(&tw_rise)),
    );
    push(
        "pid_rise",
        "PID rises faster than twisting at every φ (Sec. V-C)",
        pid_rise.iter().zip(&tw_rise).all(|(p, t)| p < t),
        format!(
            "rise time PID {} s, twisting {} s",
            list(&pid_rise),
            list(&tw_rise)
        ),
    );
    push(
        "ad_rise",
        "The adaptive law rises faster than twisting at 0°, 90° and 180° (Sec. V-C)",
        (0..3).all(|i| ad_rise[i] < tw_rise[i]),
        format!(
            "rise time adaptive {} s, twisting {} s",
            list(&ad_rise),
            list(&tw_rise)
        ),
    );
    let tw_j = metric(cells, "twisting", |m| Some(m.joule_ma2s));
    let pid_j = metric(cells, "pid", |m| Some(m.joule_ma2s));
    let ad_j = metric(cells, "adaptive", |m| Some(m.joule_ma2s));
    let ratio: Vec<f64> = tw_j.iter().zip(&pid_j).map(|(a, b)| a / b).collect();
    push(
        "joule",
        "Twisting's Joule loss is at most 25 % of PID's at every φ (Sec. V-C: over 84 % lower)",
        ratio.iter().all(|r| *r <= 0.25),
        format!("twisting/PID Joule at 0/90/180/360°: {}", list(&ratio)),
    );
    push(
        "tw_joule_360",
        "Twisting's Joule loss is least at 360° (Sec. V-C: 40 % below 0°)",
        (0..3).all(|i| tw_j[3] < tw_j[i]),
        format!("twisting Joule at 0/90/180/360°: {} mA²·s", list(&tw_j)),
    );
    let ad_itae = metric(cells, "adaptive", |m| Some(m.itae_deg_s));
    push(
        "tw_beats_ad_itae",
        "At 360° twisting's ITAE is at least 50 % below the adaptive law's (Sec. V-C: 85 %)",
        tw_itae[3] <= 0.5 * ad_itae[3],
        format!(
            "ITAE at 360°: twisting {:.3}, adaptive {:.3} deg·s",
            tw_itae[3], ad_itae[3]
        ),
    );
    push(
        "tw_beats_ad_joule",
        "At 360° twisting's Joule loss is at least 50 % below the adaptive law's (Sec. V-C: 91 %)",
        tw_j[3] <= 0.5 * ad_j[3],
        format!(
            "Joule at 360°: twisting {:.0}, adaptive {:.0} mA²·s",
            tw_j[3], ad_j[3]
        ),
    );
    let sig_obs = metric(cells, "twisting", |m| Some(m.sigma_obs_deg_s));
    let sig_bd = metric(cells, "twisting", |m| Some(m.sigma_bd_deg_s));
    let sig_ratio: Vec<f64> = sig_obs.iter().zip(&sig_bd).map(|(a, b)| a / b).collect();
    push(
        "sigma",
        "The super-twisting σ is at most 6 % of the backward-difference σ (Sec. V-C: over 94 % lower)",
        sig_ratio.iter().all(|r| *r <= 0.06),
        format!(
            "σ observer / σ backward difference at 0/90/180/360°: {} ({} vs {} deg/s)",
            list(&sig_ratio),
            list(&sig_obs),
            list(&sig_bd)
        ),
    );
    let mae = |load| {
        let s = fig11_scenario(base, 90.0, load);
        Metrics::of(&run(&s), &s).mae_deg.unwrap_or(f64::NAN)
    };
    let (free, loaded) = (mae(0.0), mae(0.25));
    let growth = loaded - free;
    push(
        "fig11",
        "At 1 Hz and φ = 90°, the sine error is under 2° with no load, and 0.25 kg adds between 0 and 1° (Sec. V-C, Fig. 11)",
        free < 2.0 && (0.0..1.0).contains(&growth),
        format!("mean |error| {free:.3}° with no load, {loaded:.3}° with 0.25 kg: {growth:+.3}°"),
    );
    out
}
