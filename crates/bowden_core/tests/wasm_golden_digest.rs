//! The golden digest under wasm32 (Node, wasm-bindgen-test): the same
//! constant as natively.
#![cfg(target_arch = "wasm32")]

mod common;

use bowden_core::{run, Scenario};
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn default_scenario_digest_is_the_golden_constant_in_wasm() {
    assert_eq!(
        run(&Scenario::default()).digest_hex(),
        common::golden::DEFAULT_SCENARIO
    );
}
