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

pub use rig::{recording_columns, recording_csv, Recording, Rig, VirtualRig};

use bowden_core::figures::figure as core_figure;
use bowden_core::{export, gain_check, link, run, table1, Metrics, Scenario, Trajectory, PARAMS};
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

/// Table I on top of the scenario of `link` (strict: a bad link is an error):
/// `{cells: [{ctrl, phi_deg, metrics, digest}], trends: [{claim, holds, detail}]}`.
#[wasm_bindgen]
pub fn table1(link: &str) -> Result<JsValue, JsError> {
    let base = link::decode(link).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&table1::table1(&base))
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
    let base = link::decode(link).map_err(|e| JsError::new(&e.to_string()))?;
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

    /// The canonical link fragment of the current scenario (`v=2&…`).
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

    /// The last run as CSV, with the same columns and bytes as `bowden run --format csv`.
    pub fn csv(&self) -> String {
        export::csv(&self.trajectory)
    }

    /// The last run's summary as JSON text, as `bowden run --format json`
    /// prints it: link, digest, samples, metrics and gain check.
    pub fn json(&self) -> Result<String, JsError> {
        let summary = export::Summary::of(&self.scenario, &self.trajectory, &self.metrics);
        Ok(summary.to_json())
    }
}
