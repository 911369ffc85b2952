//! The verdict of each of the paper's trends at the calibrated defaults is
//! pinned here, so a change that flips one fails a test rather than being
//! regenerated into docs/REPRODUCTION.md unnoticed. Each trend that does not
//! hold carries its reason.
#![cfg(not(target_arch = "wasm32"))]

use bowden_core::table1::table1;
use bowden_core::Scenario;

/// (trend key, holds at the calibrated defaults, holds under sto_implicit).
const VERDICTS: &[(&str, bool, bool)] = &[
    ("tw_sse", true, false),
    ("pid_sse", true, true),
    ("pid_itae", true, true),
    ("tw_beats_pid", true, false),
    ("tw_itae_54", true, false),
    ("pid_beats_tw_0", true, true),
    ("tw_itae_0", true, true),
    ("tw_os", true, true),
    ("tw_rise", true, true),
    ("pid_rise", true, false),
    ("ad_rise", true, true),
    ("joule", false, false),
    ("tw_joule_360", false, false),
    ("tw_beats_ad_itae", true, false),
    ("tw_beats_ad_joule", false, false),
    ("sigma", false, true),
    ("fig11", true, false),
];

#[test]
fn every_trend_has_its_pinned_verdict_under_both_observers() {
    let explicit = table1(&Scenario::default());
    let mut s = Scenario::default();
    s.set("obs", "sto_implicit").unwrap();
    let implicit = table1(&s);
    let got: Vec<(&str, bool, bool)> = explicit
        .trends
        .iter()
        .zip(&implicit.trends)
        .map(|(e, i)| (e.key, e.holds, i.holds))
        .collect();
    assert_eq!(got, VERDICTS);
}

#[test]
fn the_headline_holds_twisting_keeps_its_accuracy_as_pid_degrades() {
    // The paper's point, on the default page: at every bend the twisting law
    // ends within 0.24° while the PID's ITAE grows at least threefold, and
    // twisting beats PID on ITAE from 90° on.
    let t = table1(&Scenario::default());
    let itae = |ctrl, i| t.cell(ctrl, i).unwrap().metrics.itae_deg_s;
    for i in 0..4 {
        let sse = t.cell("twisting", i).unwrap().metrics.sse_deg.unwrap();
        assert!(sse.abs() < 0.24, "twisting at column {i}: {sse}");
    }
    assert!(itae("pid", 3) >= 3.0 * itae("pid", 0));
    for i in 1..4 {
        assert!(itae("twisting", i) < itae("pid", i), "column {i}");
    }
}

#[test]
fn a_trend_that_does_not_hold_says_why_and_one_that_holds_says_nothing() {
    for t in table1(&Scenario::default()).trends {
        if t.holds {
            assert!(t.reason.is_empty(), "{}", t.key);
        } else {
            assert!(t.reason.len() > 100, "{}: {}", t.key, t.reason);
        }
    }
}

#[test]
fn the_fig11_trend_fails_when_the_load_lowers_the_error() {
    // The version-1 model: 0.25 kg *lowers* the sine error (0.167° → 0.128°).
    // The paper says the load adds under 1°; a negative growth is not that.
    let t = table1(&Scenario::defaults_of("1"));
    let fig11 = t.trends.iter().find(|t| t.key == "fig11").unwrap();
    assert!(!fig11.holds, "{}", fig11.detail);
    assert!(fig11.detail.contains("-0.0"), "{}", fig11.detail);
}
