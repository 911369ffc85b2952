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
fn the_seed_changes_the_noise_and_the_jitter_and_nothing_else() {
    let mut a = Scenario::default();
    a.set("noise_counts", "2").unwrap();
    a.set("jitter_ms", "0").unwrap();
    let mut b = a.clone();
    b.set("seed", "2").unwrap();
    assert_ne!(run(&a).digest(), run(&b).digest());
    a.set("noise_counts", "0").unwrap();
    b.set("noise_counts", "0").unwrap();
    assert_eq!(run(&a).digest(), run(&b).digest());
    // The sample-time jitter draws on the seed too.
    a.set("jitter_ms", "1").unwrap();
    b.set("jitter_ms", "1").unwrap();
    assert_ne!(run(&a).digest(), run(&b).digest());
}

#[test]
fn sample_jitter_reads_as_speed_to_the_backward_difference() {
    // A late sample divided by the nominal h is a velocity error in motion:
    // σ (22) of the backward difference grows, the observer's hardly moves.
    let sigmas = |jitter: &str| {
        let mut s = Scenario::default();
        s.set("noise_counts", "0").unwrap();
        s.set("jitter_ms", jitter).unwrap();
        let m = bowden_core::Metrics::of(&run(&s), &s);
        (m.sigma_bd_deg_s, m.sigma_obs_deg_s)
    };
    let ((bd0, obs0), (bd1, obs1)) = (sigmas("0"), sigmas("1.5"));
    assert!(bd1 > 2.0 * bd0, "{bd0} → {bd1}");
    assert!((obs1 / obs0 - 1.0).abs() < 0.05, "{obs0} → {obs1}");
}

#[test]
fn the_capstan_fit_digest_is_its_committed_constant() {
    assert_eq!(
        common::golden::capstan_fit().digest_hex(),
        common::golden::CAPSTAN_FIT
    );
}

#[test]
fn a_small_calibration_gives_its_committed_digest() {
    let c = common::golden::small_calibration();
    assert_eq!(
        c.digest_hex(),
        common::golden::SMALL_CALIBRATION,
        "{:?}",
        c.fit.values
    );
    // The descent moved and lowered the cost: the digest pins the solver's
    // own arithmetic, not only the runs at the start.
    assert!(
        c.fit.cost < c.fit.start_cost,
        "{} → {}",
        c.fit.start_cost,
        c.fit.cost
    );
}

#[test]
fn a_calibration_run_in_stages_gives_the_same_bits() {
    // As the page's workers run it: the search in chunks, computed out of
    // order and put back in place, each descent on its own, then the finish.
    use bowden_core::calibrate::{best_starts, calibrate, descend, finish, search_costs};
    let base = Scenario::defaults_of("1");
    for descents in [1, 2] {
        let options = bowden_core::calibrate::CalibrationOptions {
            descents,
            ..common::golden::small_calibration_options()
        };
        let mut costs = search_costs(&base, &options, 3..options.samples + 1);
        let mut first = search_costs(&base, &options, 0..3);
        first.append(&mut costs);
        let starts = best_starts(&first, &options);
        assert_eq!(starts.len(), descents);
        let mut fits: Vec<_> = starts
            .iter()
            .rev()
            .map(|&k| descend(&base, &options, k).expect("valid options"))
            .collect();
        fits.reverse();
        let staged = finish(&base, &options, fits).expect("a fit");
        let whole = calibrate(&base, &options).expect("a fit");
        assert_eq!(
            staged.digest_hex(),
            whole.digest_hex(),
            "descents = {descents}"
        );
        if descents == 1 {
            assert_eq!(staged.digest_hex(), common::golden::SMALL_CALIBRATION);
        }
    }
}
