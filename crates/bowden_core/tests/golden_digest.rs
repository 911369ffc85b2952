//! The digest of fixed scenarios (one per model, controller and experiment)
//! is a committed constant. The same cases run under Node on wasm32
//! (`wasm_golden_digest.rs`), so the two builds agree bit for bit.

mod common;

use bowden_core::{link, run, Scenario};

#[test]
fn every_golden_scenario_digest_is_its_committed_constant() {
    let mut wrong = Vec::new();
    for (l, digest) in common::golden::CASES {
        let got = run(&link::decode(l).unwrap()).digest_hex();
        if got != *digest {
            wrong.push(format!("{l}: {got} (committed {digest})"));
        }
    }
    assert!(wrong.is_empty(), "digests changed:\n{}", wrong.join("\n"));
}

#[test]
fn same_scenario_twice_gives_the_same_bits() {
    let mut s = Scenario::default();
    s.set("noise_counts", "2").unwrap();
    assert_eq!(run(&s), run(&s));
}

#[test]
fn the_seed_changes_the_noise_and_only_the_noise() {
    let mut a = Scenario::default();
    a.set("noise_counts", "2").unwrap();
    let mut b = a.clone();
    b.set("seed", "2").unwrap();
    assert_ne!(run(&a).digest(), run(&b).digest());
    a.set("noise_counts", "0").unwrap();
    b.set("noise_counts", "0").unwrap();
    assert_eq!(run(&a).digest(), run(&b).digest());
}

#[test]
fn the_capstan_fit_digest_is_its_committed_constant() {
    assert_eq!(
        common::golden::capstan_fit().digest_hex(),
        common::golden::CAPSTAN_FIT
    );
}
