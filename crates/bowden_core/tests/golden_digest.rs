//! The digest of a fixed scenario is a committed constant. The same test runs
//! under Node on wasm32 (`wasm_golden_digest.rs`), so the two builds agree bit
//! for bit.

mod common;

use bowden_core::{run, Scenario};

#[test]
fn default_scenario_digest_is_the_golden_constant() {
    assert_eq!(
        run(&Scenario::default()).digest_hex(),
        common::golden::DEFAULT_SCENARIO
    );
}

#[test]
fn same_scenario_twice_gives_the_same_bits() {
    let mut s = Scenario::default();
    s.set("obs", "sto_explicit").unwrap();
    assert_eq!(run(&s), run(&s));
}
