//! The golden digests under wasm32 (Node, wasm-bindgen-test): the same
//! constants as natively, for a scenario of each model.
#![cfg(target_arch = "wasm32")]

mod common;

use bowden_core::{link, run};
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn every_golden_scenario_digest_is_its_committed_constant_in_wasm() {
    for (l, digest) in common::golden::CASES {
        let s = link::decode(l).unwrap();
        assert_eq!(run(&s).digest_hex(), *digest, "{l}");
    }
}

#[wasm_bindgen_test]
fn the_capstan_fit_digest_is_its_committed_constant_in_wasm() {
    assert_eq!(
        common::golden::capstan_fit().digest_hex(),
        common::golden::CAPSTAN_FIT
    );
}

#[wasm_bindgen_test]
fn a_small_calibration_gives_its_committed_digest_in_wasm() {
    let c = common::golden::small_calibration();
    assert_eq!(
        c.digest_hex(),
        common::golden::SMALL_CALIBRATION,
        "{:?}",
        c.params
    );
}
