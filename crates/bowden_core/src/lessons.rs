//! Guided lessons and the presets menu.
//!
//! A lesson is a short path through the simulator: 3–5 steps, each an
//! experiment link that changes one thing from the step before, with what
//! to notice, and a question at the end. The text quotes no number by
//! hand: every number is a placeholder filled from a run of the step (or an
//! earlier step of the same lesson), from the step's own settings, or from
//! the paper's tables. So the page and `bowden lesson` print the same text,
//! and a recalibrated default changes the numbers, never leaves them stale.
//!
//! Placeholders, in braces:
//! - a metric of this step's run: `{sse}`, `{overshoot}`, `{rise}`,
//!   `{itae}`, `{joule}`, `{sigma_obs}`, `{sigma_bd}`, `{mae}`, `{delay}`;
//! - a number of the step's plant: `{capstan}` (e^(μφ)), `{breakaway}`
//!   (the friction at rest, N·m), `{w_bound}` (the bound λ0 of w, rad/s²);
//! - the gain check of the step: `{fails}`, its failing conditions;
//! - a parameter of the step: `{p:phi_deg}`;
//! - any of these at an earlier step: `{itae@1}`;
//! - the ratio of two: `{itae@3 / itae@4}`, printed as `2.3×`;
//! - the paper's Table I: `{paper:pid.itae.360}`, and Fig. 11's mean
//!   errors: `{paper:fig11.90.0.25}`.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::figures::{fig11_scenario, FIG11_PAPER, PAPER_PHIS_DEG};
use crate::gain_check;
use crate::link;
use crate::metrics::Metrics;
use crate::params::ParamSpec;
use crate::plant::PlantParams;
use crate::scenario::{ControllerKind, Scenario};
use crate::sim::run;
use crate::table1::{self, CONTROLLERS, PAPER};

/// One step of a lesson.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// A short title: what this step sets.
    pub title: &'static str,
    /// The experiment link of the step (`v=3&…`).
    pub link: &'static str,
    /// What to do, look at and notice, with placeholders.
    pub notice: &'static str,
}

/// A guided lesson.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lesson {
    /// Its key in links: `#lesson=<id>&step=<n>`.
    pub id: &'static str,
    /// Its title.
    pub title: &'static str,
    /// One sentence: what it teaches.
    pub summary: &'static str,
    /// 3–5 steps; each changes one setting of the step before.
    pub steps: &'static [Step],
    /// The question to answer at the end, with placeholders.
    pub question: &'static str,
}

/// Every lesson, in the order the page lists them.
pub const LESSONS: &[Lesson] = &[
    Lesson {
        id: "capstan",
        title: "Capstan friction and the bending angle φ",
        summary: "Friction in a bent sheath grows exponentially with the total bending angle: the capstan law (1).",
        steps: &[
            Step {
                title: "A straight sheath, under PID",
                link: "v=3&ctrl=pid",
                notice: "φ = {p:phi_deg}: the capstan factor e^(μφ) is {capstan}, and the friction at rest is {breakaway}. PID ends {sse} from the step. In Fig. 2, the marker sits at the left end of the curves.",
            },
            Step {
                title: "Bend the sheath to a quarter turn",
                link: "v=3&ctrl=pid&phi_deg=90",
                notice: "φ = {p:phi_deg}: e^(μφ) = {capstan}, so the friction at rest is {breakaway}, {breakaway@2 / breakaway@1} that of the straight sheath. PID ends {sse} from the step. Watch the tension along the sheath fall from the motor side in the drawing.",
            },
            Step {
                title: "Half a turn",
                link: "v=3&ctrl=pid&phi_deg=180",
                notice: "φ = {p:phi_deg}: e^(μφ) = {capstan}, the friction at rest {breakaway}. Each equal step in φ multiplies the cable friction by the same factor; the pretension term adds a part that saturates.",
            },
            Step {
                title: "A full turn",
                link: "v=3&ctrl=pid&phi_deg=360",
                notice: "φ = {p:phi_deg}: e^(μφ) = {capstan}, the friction at rest {breakaway}, {breakaway@4 / breakaway@1} that at φ = {p:phi_deg@1}. PID now ends {sse} from the step (it was {sse@1}), and its ITAE is {itae} against {itae@1}.",
            },
        ],
        question: "The capstan law depends on μ and φ only through their product μφ. At φ = {p:phi_deg} and μ = {p:mu}, which μ gives the same e^(μφ), and so the same cable friction, at half the bend? Set φ and μ and check the friction at rest in Fig. 2.",
    },
    Lesson {
        id: "linearisation",
        title: "Why feedback linearisation (11)",
        summary: "The controller cancels the friction it can predict from φ and μ; without that, twisting alone stalls in a bent sheath.",
        steps: &[
            Step {
                title: "Twisting at a full turn, the bend known",
                link: "v=3&phi_deg=360",
                notice: "The linearisation (11) takes the plant's own φ = {p:phi_deg} (φ in the linearisation: true) and cancels the predicted friction. Twisting ends {sse} from the step, ITAE {itae}.",
            },
            Step {
                title: "The controller assumes a straight sheath",
                link: "v=3&phi_deg=360&phi_ref_src=given",
                notice: "Now (11) uses φ_ref = {p:phi_ref_deg} while the sheath is bent {p:phi_deg}: the friction it does not predict is left to the twisting law. It stalls {sse} from the step; the ITAE is {itae}, {itae@2 / itae@1} that of step 1. Look at θ: it stops short and stays there.",
            },
            Step {
                title: "Tell the controller the bend",
                link: "v=3&phi_deg=360&phi_ref_src=given&phi_ref_deg=360",
                notice: "With φ_ref = {p:phi_ref_deg} = φ, (11) cancels the capstan friction again: the error is back to {sse}, the ITAE {itae}. This is what a bending sensor on an exosuit would buy.",
            },
            Step {
                title: "Assume no friction at all",
                link: "v=3&phi_deg=360&phi_ref_src=given&phi_ref_deg=360&mu_ref=0",
                notice: "With μ_ref = {p:mu_ref} the linearisation predicts no capstan friction, whatever φ_ref says: the run stalls at {sse}, ITAE {itae}, as in step 2.",
            },
        ],
        question: "Step 2's twisting law is a finite-time controller, yet it stalls. Which term of the disturbance w (12) does it face there that it does not in step 1? Its gain check reads: {fails@2}. Which of those conditions speaks of that disturbance?",
    },
    Lesson {
        id: "headline",
        title: "Twisting against PID as φ grows (the paper's headline)",
        summary: "Table I: the twisting controller keeps its accuracy as the sheath bends, while PID's error grows.",
        steps: &[
            Step {
                title: "Twisting, straight sheath",
                link: "v=3",
                notice: "The Table I cell twisting at φ = {p:phi_deg}: steady-state error {sse}, ITAE {itae}, overshoot {overshoot}. The paper: error {paper:twisting.sse.0}, ITAE {paper:twisting.itae.0}.",
            },
            Step {
                title: "Twisting, a full turn",
                link: "v=3&phi_deg=360",
                notice: "Twisting at φ = {p:phi_deg}: error {sse} (it was {sse@1}), ITAE {itae}, {itae@2 / itae@1} that at {p:phi_deg@1}. The overshoot falls to {overshoot}: the friction damps it. The paper: error {paper:twisting.sse.360}, ITAE {paper:twisting.itae.360}.",
            },
            Step {
                title: "PID at the same full turn",
                link: "v=3&phi_deg=360&ctrl=pid",
                notice: "PID at φ = {p:phi_deg}: error {sse}, ITAE {itae}, {itae@3 / itae@2} that of twisting here. The paper: error {paper:pid.sse.360}, ITAE {paper:pid.itae.360}.",
            },
            Step {
                title: "PID, straight sheath",
                link: "v=3&ctrl=pid",
                notice: "PID at φ = {p:phi_deg}: error {sse}, ITAE {itae}. Here PID beats twisting ({itae@1}). From {p:phi_deg@4} to {p:phi_deg@3} PID's ITAE grows {itae@3 / itae@4} and its error {sse@3 / sse@4}; twisting's ITAE changes {itae@2 / itae@1}. The paper: PID's ITAE grows from {paper:pid.itae.0} to {paper:pid.itae.360}.",
            },
        ],
        question: "The paper reports twisting's ITAE over 54 % below PID's at its two largest bends; this model gives PID {itae@3 / itae@2} twisting's at φ = {p:phi_deg@3}. Which part of the plant would have to be stronger for PID to degrade as much as the paper's did? Open Table I and read the trend list under it.",
    },
    Lesson {
        id: "observer",
        title: "The observer: explicit against implicit, and chattering",
        summary: "The super-twisting observer (15) estimates the velocity; how it is discretised at h = 5 ms decides its noise, and the noise decides whether twisting stalls.",
        steps: &[
            Step {
                title: "The explicit observer, as the paper writes it",
                link: "v=3",
                notice: "The velocity plot: the observer's estimate σ = {sigma_obs} against the backward difference's {sigma_bd} (σ of (22)). Explicit Euler at h = {p:h_ms} leaves the observer in a two-period cycle at rest: its estimate chatters. The paper: {paper:sigma.obs.0} against {paper:sigma.bd.0}.",
            },
            Step {
                title: "The implicit (backward Euler) observer",
                link: "v=3&obs=sto_implicit",
                notice: "The same observer, solved implicitly in closed form: σ falls to {sigma_obs}, {sigma_obs@2 / sigma_bd@2} that of the backward difference's {sigma_bd}. The error is {sse}, ITAE {itae}.",
            },
            Step {
                title: "Bend the sheath a full turn",
                link: "v=3&obs=sto_implicit&phi_deg=360",
                notice: "With the quiet observer at φ = {p:phi_deg}, twisting stalls {sse} from the step (ITAE {itae}): the velocity estimate is at rest, so the law's output stops growing before the friction breaks away.",
            },
            Step {
                title: "Back to the explicit observer",
                link: "v=3&obs=sto_explicit&phi_deg=360",
                notice: "The chattering estimate dithers the torque and breaks the stiction: the error is {sse}, ITAE {itae}, at a σ of {sigma_obs}. A noisy estimate that helps is a modelling fact to question, not a virtue.",
            },
            Step {
                title: "No observer: the backward difference",
                link: "v=3&obs=diff&phi_deg=360",
                notice: "The law fed the backward difference of the encoder: error {sse}, ITAE {itae}, σ {sigma_obs}.",
            },
        ],
        question: "Step 3's observer is about {sigma_obs@4 / sigma_obs@3} quieter than step 4's, yet step 4 tracks better. What would a real motor's current loop and encoder add that might play the part of step 4's dither?",
    },
    Lesson {
        id: "gains",
        title: "The gain conditions (14), (16) and (19), and what breaks",
        summary: "Theorems 1 and 2 give sufficient conditions on the gains; the live gain check evaluates them. Sufficient is not necessary, and some violations break the run.",
        steps: &[
            Step {
                title: "The paper's gains",
                link: "v=3",
                notice: "The gain check at the paper's gains: {fails}. Yet the run settles {sse} from the step. The conditions are sufficient for every disturbance under the bound λ0 = {w_bound}, not necessary for this one.",
            },
            Step {
                title: "Raise λ1 past λ0, so (14) holds",
                link: "v=3&l1=8",
                notice: "λ1 = {p:l1}: the gain check now fails only {fails}. The error is {sse}, the ITAE {itae}, against {itae@1} at λ1 = {p:l1@1}.",
            },
            Step {
                title: "Break (16): α no longer 1 − ε",
                link: "v=3&l1=8&alpha=0.7",
                notice: "α = {p:alpha} with ε = {p:eps}: {fails}. The law and the observer no longer share the homogeneity Theorem 2 rests on. The run: error {sse}, overshoot {overshoot}, ITAE {itae} against {itae@2}.",
            },
            Step {
                title: "Break the explicit scheme (15): k2 far too large",
                link: "v=3&l1=8&alpha=0.7&k2=20000",
                notice: "On top of that, k2 = {p:k2}: {fails}. Explicit Euler at h = {p:h_ms} is unstable for this gain: the estimate diverges, and the run's error reads {sse}, σ {sigma_obs}. On the rig this stops the run as a fault within one period.",
            },
        ],
        question: "Condition (19) asks k3 > λ0·k1/k2. With the paper's k1 and k2, how large would k3 have to be at this φ, and what would that do to the observer's noise? Set k3 and watch σ.",
    },
    Lesson {
        id: "fig11",
        title: "Sine tracking under load (Fig. 11)",
        summary: "A 1 Hz sine with φ_ref = 90°, under 0, 0.25 and 0.5 kg, at φ = 90° and 180°.",
        steps: &[
            Step {
                title: "No load, φ = 90°",
                link: "v=3&exp=sine&phi_ref_src=given&phi_ref_deg=90&l1=6&k1=600&phi_deg=90",
                notice: "The mean tracking error after the first period is {mae} (the paper: {paper:fig11.90.0}), the largest zero-crossing delay {delay}.",
            },
            Step {
                title: "Add 0.25 kg",
                link: "v=3&exp=sine&phi_ref_src=given&phi_ref_deg=90&l1=6&k1=600&phi_deg=90&load_kg=0.25",
                notice: "With {p:load_kg} on the arm, the mean error is {mae} (the paper: {paper:fig11.90.0.25}), {mae@2 / mae@1} the unloaded one.",
            },
            Step {
                title: "Add 0.5 kg",
                link: "v=3&exp=sine&phi_ref_src=given&phi_ref_deg=90&l1=6&k1=600&phi_deg=90&load_kg=0.5",
                notice: "With {p:load_kg}: mean error {mae} (the paper: {paper:fig11.90.0.5}), delay {delay}.",
            },
            Step {
                title: "Bend to φ = 180°, the controller still assuming 90°",
                link: "v=3&exp=sine&phi_ref_src=given&phi_ref_deg=90&l1=6&k1=600&phi_deg=180&load_kg=0.5",
                notice: "φ = {p:phi_deg} with φ_ref = {p:phi_ref_deg}: mean error {mae} (the paper: {paper:fig11.180.0.5}), {mae@4 / mae@3} that at {p:phi_deg@3}.",
            },
        ],
        question: "The paper's error grows with the load at both bends. In this model it changes {mae@2 / mae@1} from {p:load_kg@1} to {p:load_kg@2}. Is the load's gravity torque at the arm large next to the friction at rest ({breakaway})?",
    },
    Lesson {
        id: "rig",
        title: "The same controller on the virtual rig",
        summary: "The hardware link runs this controller and observer against an emulated LK motor over the same CAN bytes as the real one.",
        steps: &[
            Step {
                title: "Simulate, then run it on the virtual rig",
                link: "v=3",
                notice: "The simulation: error {sse}, ITAE {itae}, Joule {joule}. In the hardware panel, choose the virtual rig, then Connect, Arm and Run the experiment: the rig's metrics appear beside its plot. They differ from these because the rig's loop is paced by the browser's timers and its plant starts where the arm is.",
            },
            Step {
                title: "Bend the rig's sheath",
                link: "v=3&phi_deg=180",
                notice: "The virtual rig's plant follows φ = {p:phi_deg}. The simulation: error {sse}, ITAE {itae}. Run it on the rig again and compare its metrics with these; its commands go out every h = {p:h_ms}.",
            },
            Step {
                title: "Drive it with the backward difference",
                link: "v=3&phi_deg=180&obs=diff",
                notice: "The same bytes, with the law fed the backward difference: the simulation gives σ {sigma_obs} against {sigma_obs@2} with the observer. Press STOP (or Escape) during a run: the motor is sent off at once.",
            },
        ],
        question: "Which of the rig's stop reasons would you expect if the laptop went to sleep mid-run, and what stops the motor if the page itself dies?",
    },
];

/// The lesson `id`.
pub fn lesson(id: &str) -> Option<&'static Lesson> {
    LESSONS.iter().find(|l| l.id == id)
}

/// Why a lesson step could not be rendered.
#[derive(Clone, Debug, PartialEq)]
pub enum LessonError {
    /// No lesson has this id.
    UnknownLesson(String),
    /// The step is outside 1..=steps.
    NoSuchStep {
        /// The lesson's id.
        lesson: &'static str,
        /// The step asked for.
        step: usize,
        /// How many steps it has.
        steps: usize,
    },
    /// A step's link or a placeholder is wrong: a fault of the table.
    Template(String),
}

impl core::fmt::Display for LessonError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LessonError::UnknownLesson(id) => {
                let ids: Vec<&str> = LESSONS.iter().map(|l| l.id).collect();
                write!(
                    f,
                    "no lesson `{}`; the lessons are {}",
                    crate::text::Shown(id),
                    ids.join(", ")
                )
            }
            LessonError::NoSuchStep {
                lesson,
                step,
                steps,
            } => write!(f, "lesson `{lesson}` has steps 1 to {steps}, not {step}"),
            LessonError::Template(m) => write!(f, "lesson text: {m}"),
        }
    }
}

/// One step as shown: its text with every placeholder filled.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RenderedStep {
    /// The lesson's id.
    pub lesson: &'static str,
    /// The lesson's title.
    pub lesson_title: &'static str,
    /// This step, from 1.
    pub step: usize,
    /// How many steps the lesson has.
    pub steps: usize,
    /// The step's title.
    pub title: &'static str,
    /// The step's canonical link.
    pub link: String,
    /// What changed from the step before, `key: old → new` (empty at step 1).
    pub change: String,
    /// What to notice, numbers filled in.
    pub notice: String,
    /// The lesson's question, numbers filled in (at every step).
    pub question: String,
}

/// The values a placeholder can name, for one step.
struct StepValues {
    scenario: Scenario,
    metrics: Metrics,
    plant: PlantParams,
}

impl StepValues {
    fn of(link_text: &str) -> Result<Self, LessonError> {
        let scenario = link::decode(link_text)
            .map_err(|e| LessonError::Template(format!("link `{link_text}`: {e}")))?;
        let traj = run(&scenario);
        let metrics = Metrics::of(&traj, &scenario);
        let plant = PlantParams::from_scenario(&scenario);
        Ok(Self {
            scenario,
            metrics,
            plant,
        })
    }
}

/// A number with 3 significant digits, without a trailing `.0`.
pub fn sig3(x: f64) -> String {
    if !x.is_finite() {
        return "not a number (the run diverged)".to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let mut mag = 0i32;
    let a = x.abs();
    let mut p = 1.0;
    if a >= 1.0 {
        while a >= p * 10.0 && mag < 300 {
            p *= 10.0;
            mag += 1;
        }
    } else {
        while a < p && mag > -300 {
            p /= 10.0;
            mag -= 1;
        }
    }
    let decimals = (2 - mag).max(0) as usize;
    let mut s = format!("{x:.decimals$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    s
}

/// A value with its unit, or what a missing one means.
fn with_unit(value: Option<f64>, unit: &str, missing: &str) -> String {
    match value {
        None => missing.to_string(),
        Some(v) if !v.is_finite() => sig3(v),
        Some(v) => format!("{}{unit}", sig3(v)),
    }
}

/// A named number of a step, and its unit.
fn number_of(name: &str, v: &StepValues) -> Result<(Option<f64>, &'static str), LessonError> {
    let m = &v.metrics;
    Ok(match name {
        "sse" => (m.sse_deg, "°"),
        "overshoot" => (m.overshoot_deg, "°"),
        "rise" => (m.rise_time_s, " s"),
        "itae" => (Some(m.itae_deg_s), " deg·s"),
        "joule" => (Some(m.joule_ma2s), " mA²·s"),
        "sigma_obs" => (Some(m.sigma_obs_deg_s), " °/s"),
        "sigma_bd" => (Some(m.sigma_bd_deg_s), " °/s"),
        "mae" => (m.mae_deg, "°"),
        "delay" => (m.max_delay_s, " s"),
        "capstan" => (Some(v.plant.capstan_gain()), ""),
        "breakaway" => (Some(v.plant.static_coulomb_nm()), " N·m"),
        "w_bound" => (
            Some(gain_check::check(&v.scenario).lambda0),
            " (law units)/s²",
        ),
        _ => {
            return Err(LessonError::Template(format!(
                "unknown placeholder `{name}`"
            )))
        }
    })
}

/// What a missing metric means, by name.
fn missing_text(name: &str) -> &'static str {
    match name {
        "rise" => "never (θ does not reach 90 % of the step)",
        "mae" | "delay" => "— (not a sine run)",
        _ => "—",
    }
}

/// `name@k` → (name, step index from 0), `name` → (name, current).
fn split_ref(text: &str, current: usize) -> Result<(&str, usize), LessonError> {
    match text.split_once('@') {
        None => Ok((text, current)),
        Some((name, k)) => {
            let k: usize = k
                .parse()
                .map_err(|_| LessonError::Template(format!("bad step in `{text}`")))?;
            if k == 0 || k > current + 1 {
                return Err(LessonError::Template(format!(
                    "`{text}` refers to a step after this one"
                )));
            }
            Ok((name, k - 1))
        }
    }
}

/// The paper's number `ctrl.metric.phi`, `sigma.obs|bd.phi` or
/// `fig11.phi.load`, with its unit.
fn paper_number(key: &str) -> Result<String, LessonError> {
    let bad = || LessonError::Template(format!("unknown paper number `{key}`"));
    let parts: Vec<&str> = key.split('.').collect();
    let phi_index = |text: &str| {
        let phi: f64 = text.parse().map_err(|_| bad())?;
        PAPER_PHIS_DEG
            .iter()
            .position(|&p| p == phi)
            .ok_or_else(bad)
    };
    match parts.as_slice() {
        ["fig11", phi, load @ ..] => {
            let phi: f64 = phi.parse().map_err(|_| bad())?;
            let load: f64 = load.join(".").parse().map_err(|_| bad())?;
            let (_, _, mae) = FIG11_PAPER
                .iter()
                .find(|(p, l, _)| *p == phi && *l == load)
                .ok_or_else(bad)?;
            Ok(format!("{}°", sig3(*mae)))
        }
        ["sigma", which, phi] => {
            let row = match *which {
                "obs" => 0,
                "bd" => 1,
                _ => return Err(bad()),
            };
            Ok(format!(
                "{} °/s",
                sig3(table1::PAPER_SIGMA[row][phi_index(phi)?])
            ))
        }
        [ctrl, metric, phi] => {
            let row = CONTROLLERS
                .iter()
                .position(|(_, k)| k == ctrl)
                .ok_or_else(bad)?;
            let i = phi_index(phi)?;
            let p = &PAPER[row];
            let (v, unit) = match *metric {
                "sse" => (p.sse_deg[i], "°"),
                "overshoot" => (p.overshoot_deg[i], "°"),
                "rise" => (p.rise_time_s[i], " s"),
                "itae" => (p.itae_deg_s[i], " deg·s"),
                "joule" => (p.joule_ma2s[i], " (the paper's unit)"),
                _ => return Err(bad()),
            };
            Ok(format!("{}{unit}", sig3(v)))
        }
        _ => Err(bad()),
    }
}

/// A parameter's value at a step, with its unit as people write it.
fn param_text(key: &str, v: &StepValues) -> Result<String, LessonError> {
    let spec = ParamSpec::find(key)
        .ok_or_else(|| LessonError::Template(format!("unknown parameter `{key}`")))?;
    let text = v
        .scenario
        .value_text(key)
        .ok_or_else(|| LessonError::Template(format!("no value for `{key}`")))?;
    Ok(match spec.unit {
        "" => text,
        "deg" => format!("{text}°"),
        unit => format!("{text} {unit}"),
    })
}

/// Fills one placeholder (the text between braces).
fn fill(inner: &str, values: &[StepValues], current: usize) -> Result<String, LessonError> {
    let inner = inner.trim();
    if let Some(key) = inner.strip_prefix("paper:") {
        return paper_number(key);
    }
    if let Some(rest) = inner.strip_prefix("p:") {
        let (key, k) = split_ref(rest, current)?;
        return param_text(key, &values[k]);
    }
    if let Some((a, b)) = inner.split_once('/') {
        let (na, ka) = split_ref(a.trim(), current)?;
        let (nb, kb) = split_ref(b.trim(), current)?;
        let (va, _) = number_of(na, &values[ka])?;
        let (vb, _) = number_of(nb, &values[kb])?;
        return Ok(match (va, vb) {
            (Some(a), Some(b)) if a.is_finite() && b.is_finite() && b != 0.0 => {
                format!("{}×", sig3(a / b))
            }
            _ => "— (a value is missing)".to_string(),
        });
    }
    if inner == "fails" || inner.starts_with("fails@") {
        let (_, k) = split_ref(inner, current)?;
        let check = gain_check::check(&values[k].scenario);
        let failing: Vec<String> = check
            .conditions
            .iter()
            .filter(|c| !c.holds)
            .map(|c| format!("{} {}: {}", c.equation, c.inequality, c.detail))
            .collect();
        return Ok(if failing.is_empty() {
            "every condition holds".to_string()
        } else {
            failing.join("; ")
        });
    }
    let (name, k) = split_ref(inner, current)?;
    let (v, unit) = number_of(name, &values[k])?;
    Ok(with_unit(v, unit, missing_text(name)))
}

/// Fills every placeholder of `template`.
fn render_text(
    template: &str,
    values: &[StepValues],
    current: usize,
) -> Result<String, LessonError> {
    let mut out = String::with_capacity(template.len() + 64);
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        let close = after
            .find('}')
            .ok_or_else(|| LessonError::Template("an unclosed `{`".into()))?;
        let inner = &after[..close];
        out.push_str(&fill(inner, values, current)?);
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// The keys whose values differ between two scenarios, `key: old → new`.
pub fn changes(from: &Scenario, to: &Scenario) -> Vec<String> {
    crate::params::PARAMS
        .iter()
        .filter_map(|p| {
            let a = from.value_text(p.key)?;
            let b = to.value_text(p.key)?;
            (a != b).then(|| format!("{}: {a} → {b}", p.key))
        })
        .collect()
}

/// The canonical link of step `step` (from 1) of lesson `id`, without
/// running anything: what the page loads at once, while the numbers are
/// computed.
pub fn step_link(id: &str, step: usize) -> Result<String, LessonError> {
    let lesson = lesson(id).ok_or_else(|| LessonError::UnknownLesson(id.into()))?;
    let s = lesson
        .steps
        .get(step.wrapping_sub(1))
        .ok_or(LessonError::NoSuchStep {
            lesson: lesson.id,
            step,
            steps: lesson.steps.len(),
        })?;
    let scenario = link::decode(s.link)
        .map_err(|e| LessonError::Template(format!("link `{}`: {e}", s.link)))?;
    Ok(link::encode(&scenario))
}

/// Step `step` (from 1) of lesson `id`, with its numbers: runs every step
/// of the lesson (the notice may quote earlier steps, the question any).
pub fn render_step(id: &str, step: usize) -> Result<RenderedStep, LessonError> {
    let lesson = lesson(id).ok_or_else(|| LessonError::UnknownLesson(id.into()))?;
    let steps = lesson.steps.len();
    if step == 0 || step > steps {
        return Err(LessonError::NoSuchStep {
            lesson: lesson.id,
            step,
            steps,
        });
    }
    let current = step - 1;
    let values = lesson
        .steps
        .iter()
        .map(|s| StepValues::of(s.link))
        .collect::<Result<Vec<_>, _>>()?;
    let this = &lesson.steps[current];
    let change = if current == 0 {
        String::new()
    } else {
        changes(&values[current - 1].scenario, &values[current].scenario).join(", ")
    };
    Ok(RenderedStep {
        lesson: lesson.id,
        lesson_title: lesson.title,
        step,
        steps,
        title: this.title,
        link: link::encode(&values[current].scenario),
        change,
        notice: render_text(this.notice, &values, current)?,
        question: render_text(lesson.question, &values, steps - 1)?,
    })
}

/// One entry of the presets menu.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Preset {
    /// The menu group: `Table I` or `Figures`.
    pub group: &'static str,
    /// The menu label.
    pub label: String,
    /// The experiment link it opens.
    pub link: String,
    /// The id of the page element that shows it (`plot-fig2`, …).
    pub focus: &'static str,
}

/// The presets menu: each Table I cell and each of the paper's figures.
pub fn presets() -> Vec<Preset> {
    let base = Scenario::default();
    let mut out = Vec::new();
    for (ctrl, key) in CONTROLLERS {
        for phi in PAPER_PHIS_DEG {
            out.push(Preset {
                group: "Table I",
                label: format!("{key}, φ = {}°", sig3(phi)),
                link: link::encode(&table1::scenario(&base, ctrl, phi)),
                focus: "metrics",
            });
        }
    }
    let mut phase = base.clone();
    phase.ctrl = ControllerKind::Twisting;
    let figures: [(&str, Scenario, &str); 6] = [
        (
            "Fig. 2: the disturbance w against φ",
            base.clone(),
            "plot-fig2",
        ),
        (
            "Fig. 3: the tracking-error phase portrait",
            phase.clone(),
            "plot-phase",
        ),
        (
            "Fig. 4: the observer-error phase portrait",
            phase,
            "plot-observer",
        ),
        (
            "Fig. 6: the amplitude response θs/θm",
            base.clone(),
            "plot-fig6",
        ),
        (
            "Fig. 11: a 1 Hz sine at φ = 90°, no load",
            fig11_scenario(&base, 90.0, 0.0),
            "plot-theta",
        ),
        (
            "Fig. 11: a 1 Hz sine at φ = 180°, 0.5 kg",
            fig11_scenario(&base, 180.0, 0.5),
            "plot-theta",
        ),
    ];
    for (label, s, focus) in figures {
        out.push(Preset {
            group: "Figures",
            label: label.to_string(),
            link: link::encode(&s),
            focus,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_digits_drop_trailing_zeros() {
        assert_eq!(sig3(0.029_24), "0.0292");
        assert_eq!(sig3(2.385_4), "2.39");
        assert_eq!(sig3(134.6), "135");
        assert_eq!(sig3(6_757_782.0), "6757782");
        assert_eq!(sig3(-8.3251), "-8.33");
        assert_eq!(sig3(1.0), "1");
        assert_eq!(sig3(0.0), "0");
        assert_eq!(sig3(f64::NAN), "not a number (the run diverged)");
    }

    #[test]
    fn a_placeholder_that_names_a_later_step_is_refused() {
        let v = [StepValues::of("v=3").unwrap()];
        assert!(matches!(
            fill("itae@2", &v, 0),
            Err(LessonError::Template(_))
        ));
        assert!(matches!(
            fill("nonsense", &v, 0),
            Err(LessonError::Template(_))
        ));
        assert_eq!(fill("paper:pid.itae.360", &v, 0).unwrap(), "8.27 deg·s");
        assert_eq!(fill("paper:fig11.180.0.5", &v, 0).unwrap(), "4.4°");
    }
}
