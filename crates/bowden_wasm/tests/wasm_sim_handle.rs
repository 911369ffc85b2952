//! The page's `Sim` handle under Node: the same digest as natively, columns as
//! typed arrays, and errors that name the key.
#![cfg(target_arch = "wasm32")]

#[path = "../../bowden_core/tests/common/golden.rs"]
mod golden;

use bowden_wasm::{params, Sim};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn default_sim_digest_is_the_golden_constant() {
    assert_eq!(Sim::new().digest(), golden::DEFAULT_SCENARIO);
}

#[wasm_bindgen_test]
fn columns_come_back_as_float64_arrays_of_every_sample() {
    let sim = Sim::new();
    let t = sim.column("t_s").unwrap();
    assert_eq!(t.length() as usize, sim.len());
    assert_eq!(t.get_index(1), 0.005);
    assert!(sim.column("nope").is_err());
}

#[wasm_bindgen_test]
fn bad_value_is_an_error_that_names_the_key_and_changes_nothing() {
    let mut sim = Sim::new();
    let err = sim.set("h_ms", "1000").err().unwrap();
    let error = js_sys::Error::from(JsValue::from(err));
    assert_eq!(
        String::from(error.message()),
        "`h_ms`: 1000 is out of range; allowed: 0.1 to 50 ms"
    );
    sim.run();
    assert_eq!(sim.digest(), golden::DEFAULT_SCENARIO);
}

#[wasm_bindgen_test]
fn param_table_reaches_js_with_every_key() {
    let table = js_sys::Array::from(&params().unwrap());
    assert_eq!(table.length() as usize, bowden_core::PARAMS.len());
    let first = table.get(0);
    let key = js_sys::Reflect::get(&first, &"key".into()).unwrap();
    assert_eq!(key.as_string().as_deref(), Some(bowden_core::PARAMS[0].key));
}

#[wasm_bindgen_test]
fn a_bad_link_keeps_the_good_pairs_and_names_the_bad_ones() {
    let mut sim = Sim::new();
    let errors = sim.load_link("#v=3&phi_deg=90&mu=NaN&ctrl=lqr");
    assert_eq!(errors.length(), 2);
    assert_eq!(
        errors.get(1).as_string().as_deref(),
        Some("`ctrl`: `lqr` is not an option; allowed: twisting, pid, adaptive")
    );
    assert_eq!(sim.link(), "v=3&phi_deg=90");
}

#[wasm_bindgen_test]
fn every_golden_link_gives_its_digest_through_the_handle() {
    for (l, digest) in golden::CASES {
        let mut sim = Sim::new();
        assert_eq!(sim.load_link(l).length(), 0, "{l}");
        sim.run();
        assert_eq!(sim.digest(), *digest, "{l}");
    }
}

#[wasm_bindgen_test]
fn a_command_over_its_budget_is_an_error_that_names_the_costly_keys() {
    let message = |r: Result<wasm_bindgen::JsValue, wasm_bindgen::JsError>| {
        let err: wasm_bindgen::JsValue = r.err().expect("refused").into();
        js_sys::Error::from(err)
            .message()
            .as_string()
            .unwrap_or_default()
    };
    let t = message(bowden_wasm::table1("v=2&dur_s=60&plant_dt_ms=0.01"));
    assert!(
        t.starts_with("`table1` would take the work of 8.62e7 plant sub-steps"),
        "{t}"
    );
    assert!(t.contains("`dur_s` = 60 (default 3)"), "{t}");
    let f = message(bowden_wasm::figure("fig6", "v=2&plant_dt_ms=0.01"));
    assert!(f.contains("allowed: `plant_dt_ms` ≥ 0.037"), "{f}");
    // Within the budget, the same calls run.
    assert!(bowden_wasm::figure("fig2", "v=2&plant_dt_ms=0.01").is_ok());
}
