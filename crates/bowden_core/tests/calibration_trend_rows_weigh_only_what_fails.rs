//! `bowden calibrate --trend-rows`: the paper's stated comparisons between
//! trained cells become rows of the objective, each zero while it holds and
//! otherwise its distance past the paper's threshold over its tolerance.
#![cfg(not(target_arch = "wasm32"))]

use bowden_core::calibrate::{observations, training_residuals, Readings, Tolerance};
use bowden_core::table1::table1;
use bowden_core::Scenario;

#[test]
fn trend_rows_are_zero_where_the_trend_holds_and_measure_the_miss_where_it_does_not() {
    // The v=2 defaults, the fit without these rows: one trend holds there
    // and one does not.
    let s = Scenario::defaults_of("2");
    let plain = Readings::default();
    assert!(!plain.trend_rows);
    let with_rows = Readings {
        trend_rows: true,
        ..plain
    };
    let obs = observations(&s, with_rows);
    let rows: Vec<_> = obs
        .iter()
        .filter(|o| o.what.starts_with("trend: "))
        .collect();
    assert_eq!(rows.len(), 21);
    assert_eq!(
        training_residuals(&s, with_rows).len(),
        training_residuals(&s, plain).len() + rows.len()
    );
    // Its cells without the rows are the same residuals.
    assert_eq!(
        training_residuals(&s, plain),
        observations(&s, plain)
            .iter()
            .filter(|o| o.role == bowden_core::calibrate::Role::Training)
            .map(|o| o.residual)
            .collect::<Vec<_>>()
    );

    let t = table1(&s);
    let holds = |key: &str| t.trends.iter().find(|x| x.key == key).unwrap().holds;
    // Twisting within 0.24° holds there: its four rows are zero.
    assert!(holds("tw_sse"));
    for r in rows.iter().filter(|o| o.what.contains("twisting |sse|")) {
        assert_eq!(r.residual, 0.0, "{}", r.what);
    }
    // Over 54 % below PID at 180° does not: its row is the log ratio past
    // ln 0.46 over the 10 % tolerance.
    assert!(!holds("tw_itae_54"));
    let at180 = rows
        .iter()
        .find(|o| o.what.contains("twisting over PID ITAE at 180°"))
        .unwrap();
    let itae = |ctrl, i| t.cell(ctrl, i).unwrap().metrics.itae_deg_s;
    let expected =
        ((itae("twisting", 2) / itae("pid", 2)).ln() - 0.46f64.ln()) / Tolerance::TREND_LOG;
    assert!(expected > 0.0);
    assert!(
        (at180.residual - expected).abs() < 1e-12,
        "{} vs {expected}",
        at180.residual
    );
}
