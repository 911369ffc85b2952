//! `load_comp` says whether (11) knows the arm's load. Without a load the two
//! readings are the same run bit for bit; with one, the law that does not
//! know it (`none`) rejects it as a disturbance, and Fig. 11's error grows
//! with the mass.
#![cfg(not(target_arch = "wasm32"))]

use bowden_core::figures::fig11_scenario;
use bowden_core::sim::run;
use bowden_core::{link, Metrics, Scenario};

fn with(s: &Scenario, key: &str, value: &str) -> Scenario {
    let mut s = s.clone();
    s.set(key, value).expect("a valid setting");
    s
}

#[test]
fn without_a_load_both_readings_are_the_same_run() {
    for l in [
        "v=2",
        "v=2&phi_deg=180&ctrl=adaptive",
        "v=2&exp=sine&phi_deg=90",
    ] {
        let s = link::decode(l).expect("a valid link");
        let none = with(&s, "load_comp", "none");
        assert_eq!(run(&s).digest(), run(&none).digest(), "{l}");
    }
    // Table I has no load: its reading changes nothing there.
    assert_eq!(Scenario::default().load_kg, 0.0);
}

#[test]
fn an_unknown_load_is_a_disturbance_that_grows_the_sine_error() {
    let mae = |s: &Scenario| Metrics::of(&run(s), s).mae_deg.expect("a sine");
    let base = with(&Scenario::default(), "load_comp", "known");
    let known: Vec<f64> = [0.0, 0.25, 0.5]
        .iter()
        .map(|&kg| mae(&fig11_scenario(&base, 90.0, kg)))
        .collect();
    let unknown_base = with(&base, "load_comp", "none");
    let unknown: Vec<f64> = [0.0, 0.25, 0.5]
        .iter()
        .map(|&kg| mae(&fig11_scenario(&unknown_base, 90.0, kg)))
        .collect();
    assert_eq!(known[0].to_bits(), unknown[0].to_bits());
    // Known to (11), the load hardly moves the error; unknown, each 0.25 kg
    // adds to it.
    assert!(
        unknown[1] > unknown[0] && unknown[2] > unknown[1],
        "{unknown:?}"
    );
    assert!(
        unknown[2] - unknown[0] > 2.0 * (known[2] - known[0]).abs(),
        "{known:?} {unknown:?}"
    );
}
