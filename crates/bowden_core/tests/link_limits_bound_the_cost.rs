//! No link can cost much: the table's ranges bound the run it asks for, and
//! the decoder's caps hold every link `encode` can write. The bounds are
//! computed from `PARAMS`, so widening a range there fails these tests.
#![cfg(not(target_arch = "wasm32"))]

use bowden_core::link::{self, MAX_LINK_BYTES, MAX_PAIRS, MAX_PLANT_STEPS};
use bowden_core::sim::Steps;
use bowden_core::{ParamKind, ParamSpec, Scenario, PARAMS};
use proptest::prelude::*;

/// `(min, max)` of a numeric row.
fn range(key: &str) -> (f64, f64) {
    let Some(ParamSpec {
        kind: ParamKind::Number { min, max, .. },
        ..
    }) = ParamSpec::find(key)
    else {
        panic!("`{key}` is not a numeric row");
    };
    (*min, *max)
}

#[test]
fn every_link_stays_within_max_plant_steps() {
    let (_, dur_max) = range("dur_s");
    let (h_min, h_max) = range("h_ms");
    let (dt_min, _) = range("plant_dt_ms");
    // The bound (dur/h + 1)(h/dt + 1) grows with dur, falls with dt and is
    // convex in h, so its largest value is at one end of the range of h.
    let mut worst: f64 = 0.0;
    for h in [h_min, h_max] {
        let link = format!("v=1&dur_s={dur_max}&h_ms={h}&plant_dt_ms={dt_min}");
        let s = link::decode(&link).expect("the table's own ends are valid");
        worst = worst.max(link::plant_steps_bound(&s));
        assert!(sim_steps(&s) <= link::plant_steps_bound(&s), "{link}");
    }
    assert!(
        worst <= MAX_PLANT_STEPS,
        "the table allows {worst} plant sub-steps, over MAX_PLANT_STEPS = {MAX_PLANT_STEPS}"
    );
    // The documented back-of-envelope figure: dur_s max / plant_dt_ms min.
    assert!(dur_max * 1e3 / dt_min <= worst);
}

/// The sub-steps the simulation really takes.
fn sim_steps(s: &Scenario) -> f64 {
    let steps = Steps::of(s);
    steps.periods as f64 * steps.substeps as f64
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_bound_covers_the_simulation(dur in 0.0..=1.0f64, h in 0.0..=1.0f64, dt in 0.0..=1.0f64) {
        let at = |key: &str, t: f64| {
            let (min, max) = range(key);
            (min + t * (max - min)).clamp(min, max)
        };
        let link = format!(
            "v=1&dur_s={}&h_ms={}&plant_dt_ms={}",
            at("dur_s", dur),
            at("h_ms", h),
            at("plant_dt_ms", dt)
        );
        let s = link::decode(&link).expect("values within the ranges");
        prop_assert!(sim_steps(&s) <= link::plant_steps_bound(&s), "{}", link);
        prop_assert!(link::plant_steps_bound(&s) <= MAX_PLANT_STEPS, "{}", link);
    }
}

/// The most characters a number's text can have: `-0.` and 324 decimals (the
/// last digit of the shortest round-trip form of the smallest subnormal,
/// `5e-324`), for any number below 10¹⁷ in size.
const MAX_NUMBER_CHARS: usize = 327;

#[test]
fn the_longest_link_fits_the_cap() {
    let unreserved = |t: &str| {
        t.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-._~".contains(&b))
    };
    let mut bound = "v=1".len();
    for spec in PARAMS {
        assert!(unreserved(spec.key), "`{}` would be escaped", spec.key);
        let value = match spec.kind {
            ParamKind::Number { min, max, .. } => {
                assert!(min.abs().max(max.abs()) < 1e17, "{}", spec.key);
                MAX_NUMBER_CHARS
            }
            ParamKind::Choice { options, .. } => {
                assert!(options.iter().all(|o| unreserved(o)), "{}", spec.key);
                options.iter().map(|o| o.len()).max().unwrap_or(0)
            }
        };
        bound += "&=".len() + spec.key.len() + value;
    }
    assert!(
        bound <= MAX_LINK_BYTES,
        "a link can be {bound} bytes, over MAX_LINK_BYTES = {MAX_LINK_BYTES}"
    );
    // A full link: one pair per key, plus `v`.
    assert!(PARAMS.len() < MAX_PAIRS);

    // A concrete near-worst scenario: every number at its longest text.
    let mut s = Scenario::default();
    for spec in PARAMS {
        let candidates: Vec<String> = match spec.kind {
            ParamKind::Number { min, max, .. } => {
                [min, max, -5e-324, 5e-324, 2.225_073_858_507_201e-308]
                    .iter()
                    .map(|v| format!("{v}"))
                    .collect()
            }
            ParamKind::Choice { options, .. } => options.iter().map(|o| o.to_string()).collect(),
        };
        let longest = candidates
            .iter()
            .filter(|t| s.clone().set(spec.key, t).is_ok())
            .max_by_key(|t| t.len())
            .expect("the ends of the range are valid");
        assert!(longest.len() <= MAX_NUMBER_CHARS, "{longest}");
        s.set(spec.key, longest).expect("checked above");
    }
    let long = link::encode(&s);
    assert!(long.len() <= bound, "{} > {bound}", long.len());
    assert_eq!(link::decode(&long), Ok(s));
}

mod whole_commands {
    use bowden_core::budget::{check, steps, Command, MAX_CALIBRATION_STEPS, MAX_COMMAND_STEPS};
    use bowden_core::calibrate::CalibrationOptions;
    use bowden_core::link;

    fn decode(l: &str) -> bowden_core::Scenario {
        link::decode(l).expect("a valid link")
    }

    #[test]
    fn every_command_at_the_defaults_is_within_its_budget() {
        let s = decode("v=2");
        let options = CalibrationOptions::default();
        for command in [
            Command::Run,
            Command::Table1,
            Command::Figure("fig2"),
            Command::Figure("fig6"),
            Command::Figure("fig11"),
            Command::Calibrate(&options),
        ] {
            assert!(
                check(command, &s).is_ok(),
                "{command:?}: {}",
                steps(command, &s)
            );
        }
        assert!(steps(Command::Calibrate(&options), &s) <= MAX_CALIBRATION_STEPS);
    }

    #[test]
    fn one_run_of_any_link_is_within_the_command_budget() {
        // The table's ends: the longest, finest single run.
        let s = decode("v=2&dur_s=60&h_ms=0.1&plant_dt_ms=0.01");
        assert!(steps(Command::Run, &s) <= MAX_COMMAND_STEPS);
        assert!(check(Command::Run, &s).is_ok());
    }

    #[test]
    fn a_costly_table1_is_refused_naming_the_keys_and_a_fix() {
        let s = decode("v=2&dur_s=60&plant_dt_ms=0.01");
        let err = check(Command::Table1, &s).expect_err("14 runs of 6 × 10⁶ sub-steps");
        assert_eq!(
            err.to_string(),
            "`table1` would take the work of 8.62e7 plant sub-steps here (a control period \
             counts as 12), over the 5e7 it may take; \
             costly: `dur_s` = 60 (default 3), `plant_dt_ms` = 0.01 (default 0.1); \
             allowed: `plant_dt_ms` ≥ 0.018 at these settings, or a shorter run"
        );
        // The fix it names is enough.
        let fixed = decode("v=2&dur_s=60&plant_dt_ms=0.018");
        assert!(check(Command::Table1, &fixed).is_ok());
    }

    #[test]
    fn fig6_sets_its_own_durations_so_only_the_steps_are_named() {
        let s = decode("v=2&dur_s=60&plant_dt_ms=0.01");
        let err = check(Command::Figure("fig6"), &s).expect_err("48 runs at 0.01 ms");
        let text = err.to_string();
        assert!(
            text.contains("`plant_dt_ms` = 0.01 (default 0.1)"),
            "{text}"
        );
        assert!(!text.contains("dur_s"), "{text}");
        let coarser = err
            .remedy
            .split('≥')
            .nth(1)
            .and_then(|r| r.split_whitespace().next());
        let fixed = decode(&format!(
            "v=2&plant_dt_ms={}",
            coarser.expect("a step to use")
        ));
        assert!(check(Command::Figure("fig6"), &fixed).is_ok());
    }

    #[test]
    fn a_costly_calibration_is_refused_naming_its_samples() {
        let s = decode("v=2&dur_s=30");
        let options = CalibrationOptions::default();
        let err = check(Command::Calibrate(&options), &s).expect_err("ten times the runs");
        assert!(
            err.to_string().contains("`dur_s` = 30 (default 3)"),
            "{err}"
        );
        assert!(
            err.to_string().contains("Halton points (--samples)"),
            "{err}"
        );
    }

    /// The values a refusal names (`key` ≥ x, or `key` ≥ x and `key` ≥ y),
    /// applied to the link.
    fn apply_remedy(link: &str, remedy: &str) -> Option<String> {
        let mut out = link.to_string();
        let phrase = remedy.split(" at these settings").next()?;
        for part in phrase.split(" and ") {
            let key = part.split('`').nth(1)?;
            let value = part.split(['≥', '≤']).nth(1)?.split_whitespace().next()?;
            value.parse::<f64>().ok()?;
            let kept: Vec<&str> = out
                .split('&')
                .filter(|pair| !pair.starts_with(&format!("{key}=")))
                .collect();
            out = format!("{}&{key}={value}", kept.join("&"));
        }
        Some(out)
    }

    #[test]
    fn every_refusal_names_a_value_that_brings_the_command_under() {
        // Over a grid of costly settings, for every command: a refusal names
        // one key and a value, and that value alone is enough.
        let mut refused = 0;
        for dur in ["3", "20", "60"] {
            for h in ["0.1", "0.25", "1", "5"] {
                for dt in ["0.01", "0.02", "0.05", "0.1"] {
                    let l = format!("v=2&dur_s={dur}&h_ms={h}&plant_dt_ms={dt}");
                    let s = decode(&l);
                    for command in [
                        Command::Run,
                        Command::Table1,
                        Command::Figure("fig6"),
                        Command::Figure("fig11"),
                    ] {
                        let Err(err) = check(command, &s) else {
                            continue;
                        };
                        refused += 1;
                        let fixed = apply_remedy(&l, &err.remedy)
                            .unwrap_or_else(|| panic!("{l}, {command:?}: no value in {err}"));
                        let after = check(command, &decode(&fixed));
                        assert!(
                            after.is_ok(),
                            "{l}, {command:?}: {err}; then {fixed}: {after:?}"
                        );
                    }
                }
            }
        }
        assert!(refused >= 40, "the grid holds {refused} refusals");
    }

    #[test]
    fn a_short_control_period_counts_beyond_its_sub_steps() {
        // At h = 0.1 ms and one sub-step a period, the controller, observer
        // and recording are most of the work: Fig. 11's six 60 s runs are
        // 3.6 × 10⁶ periods, refused though their sub-steps alone (7.2 × 10⁶)
        // are well under.
        let s = decode("v=2&dur_s=60&h_ms=0.1&plant_dt_ms=0.1");
        let work = bowden_core::budget::cost(Command::Figure("fig11"), &s);
        assert!(work.substeps < MAX_COMMAND_STEPS / 5.0, "{work:?}");
        let err = check(Command::Figure("fig11"), &s).expect_err("3.6e6 periods");
        assert!(
            err.to_string().contains("`h_ms` = 0.1 (default 5)"),
            "{err}"
        );
        assert!(err.remedy.starts_with("`h_ms` ≥"), "{err}");
    }

    #[test]
    fn the_bound_covers_what_a_command_really_runs() {
        // Table I's sub-steps, counted run by run, within the bound.
        let s = decode("v=2&dur_s=1&h_ms=0.7&plant_dt_ms=0.03");
        let mut real = 0.0;
        for (ctrl, _) in bowden_core::table1::CONTROLLERS {
            for phi in bowden_core::figures::PAPER_PHIS_DEG {
                let cell = bowden_core::table1::scenario(&s, ctrl, phi);
                let st = bowden_core::sim::Steps::of(&cell);
                real += (st.periods * st.substeps) as f64;
            }
        }
        assert!(real <= steps(Command::Table1, &s), "{real}");
    }
}
