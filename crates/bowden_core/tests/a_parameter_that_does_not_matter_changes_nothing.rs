//! The parameter table says when each parameter matters (`matters_when`),
//! and the page hides the others. That claim is checked here: where its
//! condition does not hold, setting the parameter to another value leaves
//! the run bit for bit as it was, and where it holds, the run changes.

use bowden_core::{run, ParamKind, Scenario, PARAMS};

/// A value of `key` other than its default, within its range.
fn other_value(kind: &ParamKind) -> String {
    match *kind {
        ParamKind::Number {
            default, min, max, ..
        } => {
            let v = if default + 0.25 * (max - min) <= max {
                default + 0.25 * (max - min)
            } else {
                default - 0.25 * (max - min)
            };
            format!("{}", v.clamp(min, max))
        }
        ParamKind::Choice { options, default } => options
            .iter()
            .find(|o| **o != default)
            .expect("a choice has two options")
            .to_string(),
    }
}

#[test]
fn every_condition_names_a_choice_and_its_options() {
    for p in PARAMS {
        for (key, values) in p.matters_when {
            let spec = bowden_core::ParamSpec::find(key)
                .unwrap_or_else(|| panic!("{}: `{key}` is not a parameter", p.key));
            let ParamKind::Choice { options, .. } = spec.kind else {
                panic!("{}: `{key}` is not a choice", p.key);
            };
            for v in *values {
                assert!(
                    options.contains(v),
                    "{}: `{key}` has no option `{v}`",
                    p.key
                );
            }
        }
    }
}

#[test]
fn where_a_parameter_does_not_matter_another_value_changes_no_bit() {
    let mut checked = 0;
    for p in PARAMS.iter().filter(|p| !p.matters_when.is_empty()) {
        // The first condition's key set to an option outside the values.
        let (key, values) = p.matters_when[0];
        let ParamKind::Choice { options, .. } = bowden_core::ParamSpec::find(key).unwrap().kind
        else {
            unreachable!()
        };
        let outside = options
            .iter()
            .find(|o| !values.contains(o))
            .expect("an option outside");
        let mut base = Scenario::default();
        base.set("dur_s", "0.5").unwrap();
        base.set(key, outside).unwrap();
        let mut changed = base.clone();
        changed.set(p.key, &other_value(&p.kind)).unwrap();
        assert_ne!(base, changed, "{}", p.key);
        assert_eq!(
            run(&base).digest_hex(),
            run(&changed).digest_hex(),
            "`{}` changed the run with `{key}` = {outside}, where the table says it does not matter",
            p.key
        );
        checked += 1;
    }
    assert!(checked >= 30, "{checked}");
}

#[test]
fn where_a_controller_or_observer_gain_matters_it_changes_the_run() {
    // The other side, for the gains: with their controller or observer
    // selected, another value moves the run.
    for p in PARAMS.iter().filter(|p| {
        p.matters_when
            .iter()
            .any(|(k, _)| *k == "ctrl" || *k == "obs")
            && matches!(p.kind, ParamKind::Number { .. })
    }) {
        let (key, values) = p.matters_when[0];
        let mut base = Scenario::default();
        base.set("dur_s", "0.5").unwrap();
        base.set(key, values[0]).unwrap();
        let mut changed = base.clone();
        changed.set(p.key, &other_value(&p.kind)).unwrap();
        assert_ne!(
            run(&base).digest_hex(),
            run(&changed).digest_hex(),
            "`{}` did not change the run with `{key}` = {}",
            p.key,
            values[0]
        );
    }
}
