//! # bowden_wasm
//!
//! Thin wasm-bindgen handles over [`bowden_core`] for the page. This crate
//! holds conversions only: no physics, no protocol logic.
//!
//! The page builds a [`Sim`], sets parameters by their table keys, runs it and
//! reads the columns as `Float64Array`s. [`params`] hands the parameter table
//! to JS, which generates its controls from it and restates nothing.
#![warn(missing_docs)]

use bowden_core::{export, run, Metrics, Scenario, Trajectory, PARAMS};
use js_sys::Float64Array;
use wasm_bindgen::prelude::*;

/// The parameter table, as an array of plain objects
/// `{key, label, unit, group, kind: {type, …}, equation, doc}`.
#[wasm_bindgen]
pub fn params() -> Result<JsValue, JsError> {
    serde_wasm_bindgen::to_value(PARAMS).map_err(|e| JsError::new(&e.to_string()))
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
        let metrics = Metrics::of_step(&trajectory);
        Sim {
            scenario,
            trajectory,
            metrics,
        }
    }

    /// Sets one parameter from text. The error names the key and what is
    /// allowed; on error nothing changes.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), JsError> {
        self.scenario
            .set(key, value)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Re-runs the current scenario.
    pub fn run(&mut self) {
        self.trajectory = run(&self.scenario);
        self.metrics = Metrics::of_step(&self.trajectory);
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

    /// The Table-I metrics of the last run, as a plain object.
    pub fn metrics(&self) -> Result<JsValue, JsError> {
        serde_wasm_bindgen::to_value(&self.metrics).map_err(|e| JsError::new(&e.to_string()))
    }

    /// The last run as CSV, with the same columns and bytes as `bowden run --format csv`.
    pub fn csv(&self) -> String {
        export::csv(&self.trajectory)
    }
}
