//! # bowden_wasm
//!
//! Thin wasm-bindgen handles over [`bowden_core`] for the page. This crate
//! holds conversions only: no physics, no protocol logic.
//!
//! The page builds a [`Sim`], loads a link or sets parameters by their table
//! keys, runs it and reads the columns as `Float64Array`s. [`params`] hands
//! the parameter table to JS, which generates its controls from it and
//! restates nothing.
#![warn(missing_docs)]
// No unwrap on anything a user can send; tests may.
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

mod rig;

pub use rig::{
    recording_columns, recording_csv, rig_adapters, rig_params, Due, GsUsbSetup, Pacing, Recording,
    Rig, VirtualRig,
};

use bowden_core::figures::figure as core_figure;
use bowden_core::{
    budget, calibrate, export, gain_check, link, run, table1, Metrics, Scenario, Trajectory, PARAMS,
};
use js_sys::{Array, Float64Array};
use serde::Serialize;
use wasm_bindgen::prelude::*;

fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    // Maps become plain objects, and `None` becomes `null`, as in the CLI's JSON.
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    value
        .serialize(&serializer)
        .map_err(|e| JsError::new(&e.to_string()))
}

/// The parameter table, as an array of plain objects
/// `{key, label, unit, group, kind: {type, …}, equation, doc}`.
#[wasm_bindgen]
pub fn params() -> Result<JsValue, JsError> {
    to_js(PARAMS)
}

/// The scenario of `link` (strict: a bad link is an error), refused if
/// `command` on it would be over its budget (`bowden_core::budget`).
fn decode_for(link: &str, command: budget::Command<'_>) -> Result<Scenario, JsError> {
    let base = link::decode(link).map_err(|e| JsError::new(&e.to_string()))?;
    budget::check(command, &base).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(base)
}

/// Table I on top of the scenario of `link` (strict: a bad link, or one over
/// the budget, is an error): `{cells: [{ctrl, phi_deg, metrics, digest}],
/// trends: [{key, claim, holds, detail, reason}]}`.
#[wasm_bindgen]
pub fn table1(link: &str) -> Result<JsValue, JsError> {
    let base = decode_for(link, budget::Command::Table1)?;
    to_js(&table1::table1(&base))
}

/// Whether `command` (`table1`, `fig6`, `fig11`, `run`) on the scenario of
/// `link` is within its budget: the page asks before it hands the work to
/// its workers, so that a costly link is refused at once.
#[wasm_bindgen(js_name = checkBudget)]
pub fn check_budget(command: &str, link: &str) -> Result<(), JsError> {
    let command = match command {
        "table1" => budget::Command::Table1,
        "run" => budget::Command::Run,
        "fig6" | "fig11" | "fig2" | "fig3" | "fig4" => budget::Command::Figure(command),
        other => {
            return Err(JsError::new(&format!(
                "unknown command `{other}`; allowed: table1, run, fig2, fig3, fig4, fig6, fig11"
            )))
        }
    };
    decode_for(link, command).map(|_| ())
}

/// One cell of Table I, `ctrl` (`twisting`, `pid`, `adaptive`) at `phi_deg`
/// on top of the scenario of `link`: `{ctrl, phi_deg, metrics, digest}`, as
/// in [`table1`]. The page's workers run the twelve in parallel.
#[wasm_bindgen(js_name = table1Cell)]
pub fn table1_cell(link: &str, ctrl: &str, phi_deg: f64) -> Result<JsValue, JsError> {
    let base = decode_for(link, budget::Command::Run)?;
    let kind = controller(ctrl)?;
    to_js(&table1::cell(&base, kind, phi_deg))
}

fn controller(key: &str) -> Result<bowden_core::ControllerKind, JsError> {
    table1::CONTROLLERS
        .iter()
        .find(|(_, k)| *k == key)
        .map(|(c, _)| *c)
        .ok_or_else(|| {
            JsError::new(&format!(
                "unknown controller `{key}`; allowed: twisting, pid, adaptive"
            ))
        })
}

/// A cell as it comes back from a worker.
#[derive(serde::Deserialize)]
struct CellIn {
    ctrl: String,
    phi_deg: f64,
    metrics: Metrics,
    digest: String,
}

/// Table I from the cells of [`table1Cell`], in any order, with the trends
/// checked on top of the scenario of `link`: what [`table1`] returns.
#[wasm_bindgen(js_name = table1Assemble)]
pub fn table1_assemble(link: &str, cells: JsValue) -> Result<JsValue, JsError> {
    let base = decode_for(link, budget::Command::Table1)?;
    let cells: Vec<CellIn> =
        serde_wasm_bindgen::from_value(cells).map_err(|e| JsError::new(&e.to_string()))?;
    let cells = cells
        .into_iter()
        .map(|c| {
            let kind = controller(&c.ctrl)?;
            let ctrl = table1::CONTROLLERS
                .iter()
                .find(|(k, _)| *k == kind)
                .map_or("twisting", |(_, key)| key);
            Ok(table1::Cell {
                ctrl,
                phi_deg: c.phi_deg,
                metrics: c.metrics,
                digest: c.digest,
            })
        })
        .collect::<Result<Vec<_>, JsError>>()?;
    to_js(&table1::assemble(&base, cells))
}

/// One amplitude ratio θs/θm of Fig. 6, in %, at `phi_deg` and `freq_hz`
/// on top of the scenario of `link`: what [`figure`]`('fig6')` computes at
/// each of its points. The page's workers run the 48 in parallel.
#[wasm_bindgen(js_name = amplitudeRatio)]
pub fn amplitude_ratio(link: &str, phi_deg: f64, freq_hz: f64) -> Result<f64, JsError> {
    let base = link::decode(link).map_err(|e| JsError::new(&e.to_string()))?;
    // The budget is checked at the link's own sub-step, as `fig6`'s is: the
    // run itself may take a coarser one (`figures::fig6_scenario`).
    let one = bowden_core::figures::amplitude_ratio_scenario(&base, phi_deg, freq_hz);
    budget::check(budget::Command::Run, &one).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(bowden_core::figures::fig6_ratio_pct(
        &base, phi_deg, freq_hz,
    ))
}

/// Fig. 6's frequencies (Hz) and the paper's bending angles (deg), in the
/// order of the figure's columns.
#[wasm_bindgen(js_name = fig6Points)]
pub fn fig6_points() -> Result<JsValue, JsError> {
    to_js(&(
        bowden_core::figures::FIG6_FREQS_HZ,
        bowden_core::figures::PAPER_PHIS_DEG,
    ))
}

/// The calibration's options from the page: `fit`, comma-separated keys
/// (empty: the default fit; bounds as `bowden calibrate --fit` gives them),
/// the search's `samples` and `descents`, and `trend_rows`, as `bowden
/// calibrate --fit … --samples … --descents … [--trend-rows]` takes them.
fn calibration_options(
    fit: &str,
    samples: usize,
    descents: usize,
    trend_rows: bool,
) -> Result<calibrate::CalibrationOptions, JsError> {
    let fit = calibrate::fit_of_keys(fit).map_err(|e| JsError::new(&e.to_string()))?;
    let mut options = calibrate::CalibrationOptions {
        fit,
        samples,
        descents,
        ..calibrate::CalibrationOptions::default()
    };
    options.readings.trend_rows = trend_rows;
    Ok(options)
}

/// The scenario of `link` and the calibration's options, refused if the
/// calibration would be over its budget.
fn calibration_of(
    link: &str,
    fit: &str,
    samples: usize,
    descents: usize,
    trend_rows: bool,
) -> Result<(Scenario, calibrate::CalibrationOptions), JsError> {
    let base = link::decode(link).map_err(|e| JsError::new(&e.to_string()))?;
    let options = calibration_options(fit, samples, descents, trend_rows)?;
    budget::check(budget::Command::Calibrate(&options), &base)
        .map_err(|e| JsError::new(&e.to_string()))?;
    Ok((base, options))
}

/// A calibration's plan on top of the scenario of `link` (see
/// [`calibration_options`] for `fit`, `samples` and `descents`), checked
/// against its budget before any work: `{points, descents, fit: [{key, lo,
/// hi}]}`, `points` being the search's start points (the base's own values
/// and `samples` Halton points).
#[wasm_bindgen(js_name = calibrationPlan)]
pub fn calibration_plan(
    link: &str,
    fit: &str,
    samples: usize,
    descents: usize,
    trend_rows: bool,
) -> Result<JsValue, JsError> {
    #[derive(Serialize)]
    struct Bound<'a> {
        key: &'a str,
        lo: f64,
        hi: f64,
    }
    #[derive(Serialize)]
    struct Plan<'a> {
        points: usize,
        descents: usize,
        fit: Vec<Bound<'a>>,
    }
    let (_, options) = calibration_of(link, fit, samples, descents, trend_rows)?;
    to_js(&Plan {
        points: options.samples + 1,
        descents: options.descents.max(1),
        fit: options
            .fit
            .iter()
            .map(|b| Bound {
                key: &b.key,
                lo: b.lo,
                hi: b.hi,
            })
            .collect(),
    })
}

/// The training cost at the search's start points `from..to`: one of the
/// chunks the page's workers share.
#[wasm_bindgen(js_name = calibrationSearch)]
pub fn calibration_search(
    link: &str,
    fit: &str,
    samples: usize,
    descents: usize,
    trend_rows: bool,
    from: usize,
    to: usize,
) -> Result<Float64Array, JsError> {
    let (base, options) = calibration_of(link, fit, samples, descents, trend_rows)?;
    let to = to.min(options.samples + 1);
    let costs = calibrate::search_costs(&base, &options, from.min(to)..to);
    Ok(Float64Array::from(costs.as_slice()))
}

/// The start points to descend from, given every start point's cost in
/// order: the `descents` lowest, the first of equals first.
#[wasm_bindgen(js_name = calibrationStarts)]
pub fn calibration_starts(
    fit: &str,
    samples: usize,
    descents: usize,
    costs: &[f64],
) -> Result<Vec<u32>, JsError> {
    // The trend rows change the costs, not which start points are best.
    let options = calibration_options(fit, samples, descents, false)?;
    if costs.len() != options.samples + 1 {
        return Err(JsError::new(&format!(
            "{} costs for {} start points",
            costs.len(),
            options.samples + 1
        )));
    }
    Ok(calibrate::best_starts(costs, &options)
        .into_iter()
        .map(|k| k as u32)
        .collect())
}

/// One Levenberg–Marquardt descent from start point `k`: the fit, to hand
/// to [`calibration_finish`] with the others.
#[wasm_bindgen(js_name = calibrationDescend)]
pub fn calibration_descend(
    link: &str,
    fit: &str,
    samples: usize,
    descents: usize,
    trend_rows: bool,
    k: usize,
) -> Result<JsValue, JsError> {
    let (base, options) = calibration_of(link, fit, samples, descents, trend_rows)?;
    let f = calibrate::descend(&base, &options, k).map_err(|e| JsError::new(&e.to_string()))?;
    // Numbers cross as JS numbers, exactly: not through text.
    f.serialize(&serde_wasm_bindgen::Serializer::new())
        .map_err(|e| JsError::new(&e.to_string()))
}

/// The calibration from its descents, in the order of
/// [`calibration_starts`]: the JSON text `bowden calibrate --link … --fit
/// … --samples … --descents … --format json` prints, byte for byte.
#[wasm_bindgen(js_name = calibrationFinish)]
pub fn calibration_finish(
    link: &str,
    fit: &str,
    samples: usize,
    descents: usize,
    trend_rows: bool,
    fits: JsValue,
) -> Result<String, JsError> {
    let (base, options) = calibration_of(link, fit, samples, descents, trend_rows)?;
    let fits: Vec<bowden_core::identify::Fit> =
        serde_wasm_bindgen::from_value(fits).map_err(|e| JsError::new(&e.to_string()))?;
    let c = calibrate::finish(&base, &options, fits).map_err(|e| JsError::new(&e.to_string()))?;
    let mut text = serde_json::to_string_pretty(&calibrate::to_json(&c))
        .map_err(|e| JsError::new(&e.to_string()))?;
    text.push('\n');
    Ok(text)
}

/// One recording for [`identify`].
#[derive(serde::Deserialize)]
struct Recorded {
    name: String,
    text: String,
    /// What is known of its run; empty: the link in its first line, if it
    /// has one, else the defaults.
    #[serde(default)]
    link: String,
}

/// Identifies `keys` (empty: the default set) from `files`
/// (`[{name, text, link}]`), as `bowden identify --format json` prints it.
#[wasm_bindgen]
pub fn identify(files: JsValue, keys: Vec<String>) -> Result<JsValue, JsError> {
    use bowden_core::ident;
    let files: Vec<Recorded> =
        serde_wasm_bindgen::from_value(files).map_err(|e| JsError::new(&e.to_string()))?;
    let mut runs = Vec::with_capacity(files.len());
    for f in &files {
        let data = ident::parse_csv(&f.name, &f.text).map_err(|e| JsError::new(&e.to_string()))?;
        let link = if f.link.trim().is_empty() {
            ident::recorded_link(&f.text)
        } else {
            f.link.trim()
        };
        let scenario = ident::scenario_of(&f.name, link).map_err(|e| JsError::new(&e))?;
        runs.push((f.name.as_str(), data, scenario));
    }
    let keys: Vec<&str> = if keys.is_empty() {
        ident::DEFAULT_FIT.to_vec()
    } else {
        keys.iter().map(String::as_str).collect()
    };
    let id = ident::identify(&runs, &keys).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&ident::to_json(&id))
}

/// What `identify` can fit, and what it fits by default:
/// `{fittable: [key], default: [key]}`.
#[wasm_bindgen(js_name = identifiable)]
pub fn identifiable() -> Result<JsValue, JsError> {
    to_js(&serde_json::json!({
        "fittable": bowden_core::ident::FITTABLE,
        "default": bowden_core::ident::DEFAULT_FIT,
    }))
}

/// A recording's time and angle, as `identify` reads them (for plotting
/// it against its re-simulation): `{t: Float64Array, thetaDeg:
/// Float64Array, link}`, `link` the one its first line names, or null.
#[wasm_bindgen(js_name = identifyRecording)]
pub fn identify_recording_columns(name: &str, text: &str) -> Result<JsValue, JsError> {
    use bowden_core::ident;
    let d = ident::parse_csv(name, text).map_err(|e| JsError::new(&e.to_string()))?;
    let deg: Vec<f64> = d
        .theta_rad
        .iter()
        .map(|r| bowden_core::math::rad_to_deg(*r))
        .collect();
    let out = js_sys::Object::new();
    let set = |k: &str, v: JsValue| js_sys::Reflect::set(&out, &k.into(), &v);
    set("t", Float64Array::from(d.t_s.as_slice()).into())
        .and_then(|_| set("thetaDeg", Float64Array::from(deg.as_slice()).into()))
        .and_then(|_| {
            set(
                "link",
                ident::link_in_csv(text).map_or(JsValue::NULL, JsValue::from),
            )
        })
        .map_err(|_| JsError::new("cannot build the recording object"))?;
    Ok(out.into())
}

/// The lessons, in the page's order:
/// `[{id, title, summary, steps: [title]}]`.
#[wasm_bindgen]
pub fn lessons() -> Result<JsValue, JsError> {
    #[derive(Serialize)]
    struct Entry {
        id: &'static str,
        title: &'static str,
        summary: &'static str,
        steps: Vec<&'static str>,
    }
    let list: Vec<Entry> = bowden_core::lessons::LESSONS
        .iter()
        .map(|l| Entry {
            id: l.id,
            title: l.title,
            summary: l.summary,
            steps: l.steps.iter().map(|s| s.title).collect(),
        })
        .collect();
    to_js(&list)
}

/// Step `step` (from 1) of lesson `id`, its numbers computed from its runs,
/// as `bowden lesson <id> --step <n> --format json` prints it:
/// `{lesson, lesson_title, step, steps, title, link, change, notice, question}`.
#[wasm_bindgen(js_name = lessonStep)]
pub fn lesson_step(id: &str, step: usize) -> Result<JsValue, JsError> {
    let r =
        bowden_core::lessons::render_step(id, step).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&r)
}

/// Where the scenario of `link` sits in Fig. 2: `[phi_deg, w_rad_s2]` at
/// its own μ (lenient: a bad key falls back to its default).
#[wasm_bindgen(js_name = fig2Marker)]
pub fn fig2_marker(link: &str) -> Vec<f64> {
    let (s, _) = link::decode_lenient(link);
    let (phi, w) = bowden_core::figures::fig2_marker(&s);
    vec![phi, w]
}

/// The canonical link of step `step` of lesson `id`, at once (no run).
#[wasm_bindgen(js_name = lessonLink)]
pub fn lesson_link(id: &str, step: usize) -> Result<String, JsError> {
    bowden_core::lessons::step_link(id, step).map_err(|e| JsError::new(&e.to_string()))
}

/// The presets menu: each Table I cell and each figure,
/// `[{group, label, link, focus}]`.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsError> {
    to_js(&bowden_core::lessons::presets())
}

/// The paper's Table I numbers, by controller:
/// `[{sse_deg: [4], overshoot_deg, rise_time_s, itae_deg_s, joule_ma2s}]`.
#[wasm_bindgen(js_name = paperTable1)]
pub fn paper_table1() -> Result<JsValue, JsError> {
    to_js(&table1::PAPER)
}

/// The data of figure `name` (`fig2`, `fig3`, `fig4`, `fig6`, `fig11`) at
/// the scenario of `link`: `{name, title, columns: [{name, values}]}`.
#[wasm_bindgen]
pub fn figure(name: &str, link: &str) -> Result<JsValue, JsError> {
    let base = decode_for(link, budget::Command::Figure(name))?;
    let fig = core_figure(name, &base).ok_or_else(|| {
        JsError::new(&format!(
            "unknown figure `{name}`; allowed: {}",
            bowden_core::figures::FIGURES.join(", ")
        ))
    })?;
    to_js(&fig)
}

/// A scenario and the result of its last run.
#[wasm_bindgen]
pub struct Sim {
    scenario: Scenario,
    trajectory: Trajectory,
    metrics: Metrics,
}

impl Default for Sim {
    fn default() -> Self {
        Self::new()
    }
}

#[wasm_bindgen]
impl Sim {
    /// A simulation of the default scenario, already run.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Sim {
        let scenario = Scenario::default();
        let trajectory = run(&scenario);
        let metrics = Metrics::of(&trajectory, &scenario);
        Sim {
            scenario,
            trajectory,
            metrics,
        }
    }

    /// Loads a link leniently: every good pair is applied, every bad one
    /// keeps its default. Returns the error messages (empty when the link is
    /// clean). Does not re-run.
    #[wasm_bindgen(js_name = loadLink)]
    pub fn load_link(&mut self, link: &str) -> Array {
        let (scenario, errors) = link::decode_lenient(link);
        self.scenario = scenario;
        errors
            .iter()
            .map(|e| JsValue::from(e.to_string()))
            .collect()
    }

    /// The canonical link fragment of the current scenario (`v=3&…`).
    pub fn link(&self) -> String {
        link::encode(&self.scenario)
    }

    /// Sets one parameter from text. The error names the key and what is
    /// allowed; on error nothing changes.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), JsError> {
        self.scenario
            .set(key, value)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// The current value of `key` as text, in the form `set` reads back.
    pub fn get(&self, key: &str) -> Option<String> {
        self.scenario.value_text(key)
    }

    /// Re-runs the current scenario.
    pub fn run(&mut self) {
        self.trajectory = run(&self.scenario);
        self.metrics = Metrics::of(&self.trajectory, &self.scenario);
    }

    /// Re-runs the current scenario from rest at `theta0_rad` instead of 0
    /// (`sim::run_from`): the twin of a rig run whose arm started there.
    #[wasm_bindgen(js_name = runFrom)]
    pub fn run_from(&mut self, theta0_rad: f64) {
        self.trajectory = bowden_core::sim::run_from(&self.scenario, theta0_rad);
        self.metrics = Metrics::of(&self.trajectory, &self.scenario);
    }

    /// The number of samples in the last run.
    #[wasm_bindgen(getter)]
    pub fn len(&self) -> usize {
        self.trajectory.len()
    }

    /// True when the last run recorded nothing.
    #[wasm_bindgen(js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.trajectory.is_empty()
    }

    /// A copy of the column `name` (one of `Trajectory::COLUMNS`).
    pub fn column(&self, name: &str) -> Result<Float64Array, JsError> {
        let col = self.trajectory.column(name).ok_or_else(|| {
            JsError::new(&format!(
                "unknown column `{name}`; allowed: {}",
                Trajectory::COLUMNS.join(", ")
            ))
        })?;
        Ok(Float64Array::from(col))
    }

    /// The determinism digest of the last run, 16 hex digits.
    pub fn digest(&self) -> String {
        self.trajectory.digest_hex()
    }

    /// The metrics of the last run, as a plain object (`null` where a metric
    /// does not apply to the experiment).
    pub fn metrics(&self) -> Result<JsValue, JsError> {
        to_js(&self.metrics)
    }

    /// The gain check of the current scenario:
    /// `{lambda0, lambda0_derived, conditions: [{equation, inequality, holds, detail}]}`.
    #[wasm_bindgen(js_name = gainCheck)]
    pub fn gain_check(&self) -> Result<JsValue, JsError> {
        to_js(&gain_check::check(&self.scenario))
    }

    /// Tension along the pulling and the returning cable, by the capstan law
    /// (1), for a torque `tau_nm` at the current scenario's φ, μ, F0 and
    /// pretension: `{pull: Float64Array, ret: Float64Array}`, `points` samples
    /// from the motor end to the secondary end, N.
    #[wasm_bindgen(js_name = tensionProfile)]
    pub fn tension_profile(&self, tau_nm: f64, points: usize) -> Result<JsValue, JsError> {
        let s = &self.scenario;
        let (pull, ret) = bowden_core::plant::friction::cable_tension_profile(
            tau_nm,
            s.rm_m,
            s.pretension_n,
            s.mu,
            bowden_core::math::deg_to_rad(s.phi_deg),
            s.f0_n,
            points.min(1024),
        );
        let out = js_sys::Object::new();
        js_sys::Reflect::set(&out, &"pull".into(), &Float64Array::from(pull.as_slice()))
            .and_then(|_| {
                js_sys::Reflect::set(&out, &"ret".into(), &Float64Array::from(ret.as_slice()))
            })
            .map_err(|_| JsError::new("cannot build the tension object"))?;
        Ok(out.into())
    }

    /// The last run as CSV, with the same bytes as `bowden run --format
    /// csv`: a first comment line names the link and the digest.
    pub fn csv(&self) -> String {
        export::csv_of_run(&self.scenario, &self.trajectory)
    }

    /// The last run's summary as JSON text, as `bowden run --format json`
    /// prints it: link, digest, samples, metrics and gain check.
    pub fn json(&self) -> Result<String, JsError> {
        let summary = export::Summary::of(&self.scenario, &self.trajectory, &self.metrics);
        Ok(summary.to_json())
    }
}

/// A tune in progress, as `bowden tune` runs it (`bowden_core::tune`):
/// the page asks it for its pending runs, has its workers run them with
/// [`tune_runs`], and tells it their metrics, step by step; between steps
/// it reports progress and can be dropped (cancelled).
#[wasm_bindgen]
pub struct TuneSession {
    tuner: bowden_core::tune::Tuner,
}

#[wasm_bindgen]
impl TuneSession {
    /// A tune of the scenario of `link` with the options as `bowden tune`'s
    /// flags take them (`mu` empty: the link's μ), checked before any work.
    #[wasm_bindgen(constructor)]
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        link: &str,
        phi: &str,
        mu: &str,
        objective: &str,
        over: &str,
        seed: &str,
        units: &str,
        generations: usize,
    ) -> Result<TuneSession, JsError> {
        let base = link::decode(link).map_err(|e| JsError::new(&format!("link: {e}")))?;
        let text = bowden_core::tune::TuneText {
            phi,
            mu: (!mu.trim().is_empty()).then_some(mu),
            objective,
            over,
            seed,
            units,
            generations,
        };
        let options = text.options().map_err(|e| JsError::new(&e.to_string()))?;
        let tuner = bowden_core::tune::Tuner::new(&base, options)
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Self { tuner })
    }

    /// The links of the current step's runs, in the order [`Self::tell`]
    /// wants their metrics.
    pub fn pending(&self) -> Vec<String> {
        self.tuner.pending_links()
    }

    /// The metrics of the pending runs, in order (what [`tune_runs`]
    /// returns, concatenated): moves to the next step.
    pub fn tell(&mut self, metrics: JsValue) -> Result<(), JsError> {
        let metrics: Vec<Metrics> =
            serde_wasm_bindgen::from_value(metrics).map_err(|e| JsError::new(&e.to_string()))?;
        self.tuner
            .tell(&metrics)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// `{step, steps, runs, candidates, best}`.
    pub fn progress(&self) -> Result<JsValue, JsError> {
        to_js(&self.tuner.progress())
    }

    /// Whether the tune is over.
    #[wasm_bindgen(js_name = isDone)]
    pub fn is_done(&self) -> bool {
        self.tuner.is_done()
    }

    /// Once done, the JSON text `bowden tune --format json` prints for the
    /// same link and flags, byte for byte; or why there is no result.
    pub fn json(&self) -> Result<String, JsError> {
        let r = self
            .tuner
            .outcome()
            .map_err(|e| JsError::new(&e.to_string()))?;
        let mut text = serde_json::to_string_pretty(&bowden_core::tune::to_json(r))
            .map_err(|e| JsError::new(&e.to_string()))?;
        text.push('\n');
        Ok(text)
    }
}

/// Runs each of `links` (a [`TuneSession`]'s pending runs) and returns
/// their metrics, in order: a worker's share of a tune's step.
#[wasm_bindgen(js_name = tuneRuns)]
pub fn tune_runs(links: Vec<String>) -> Result<JsValue, JsError> {
    let mut out = Vec::with_capacity(links.len());
    for l in &links {
        let s = link::decode(l).map_err(|e| JsError::new(&e.to_string()))?;
        out.push(Metrics::of(&run(&s), &s));
    }
    // Numbers cross as JS numbers, exactly; `None` as null.
    to_js(&out)
}
