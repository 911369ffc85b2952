//! Every scenario the table allows survives `encode` then `decode` bit for
//! bit, and its link is canonical: one link per scenario, whatever order the
//! keys were given in.
#![cfg(not(target_arch = "wasm32"))]

use bowden_core::link::{self, MAX_PLANT_STEPS};
use bowden_core::params::{V1_DEFAULTS, V2_DEFAULTS};
use bowden_core::{ParamKind, ParamSpec, Scenario, PARAMS};
use proptest::prelude::*;

/// One setting to try: a row of [`PARAMS`], how to pick the value, a point in
/// `[0, 1]` of the range and an option index.
type Setting = (usize, u8, f64, usize);

fn setting() -> impl Strategy<Value = Setting> {
    (0..PARAMS.len(), 0u8..6, 0.0..=1.0f64, any::<usize>())
}

/// The text of a valid value for `spec`: an end of the range, the default,
/// the tiniest number the range holds, or a point inside it.
fn value_text(spec: &ParamSpec, pick: u8, at: f64, option: usize) -> String {
    match spec.kind {
        ParamKind::Number {
            default,
            min,
            max,
            integer,
            ..
        } => {
            let v = match pick {
                0 => min,
                1 => max,
                2 => default,
                // The longest texts: subnormals, written out in full.
                3 if !integer && min <= 5e-324 && 5e-324 <= max => 5e-324 * (1.0 + at * 1e15),
                _ => min + at * (max - min),
            };
            let v = if integer { v.floor() } else { v }.clamp(min, max);
            format!("{v}")
        }
        ParamKind::Choice { options, .. } => options[option % options.len()].to_string(),
    }
}

fn scenario_of(settings: &[Setting]) -> Scenario {
    let mut s = Scenario::default();
    for &(row, pick, at, option) in settings {
        let spec = &PARAMS[row];
        let text = value_text(spec, pick, at, option);
        s.set(spec.key, &text)
            .unwrap_or_else(|e| panic!("{}={text}: {e}", spec.key));
    }
    s
}

/// The `key=value` pairs of a link, after `v=3`.
fn pairs(link: &str) -> Vec<(&str, &str)> {
    let rest = link.strip_prefix("v=3").expect("starts with v=3");
    rest.split('&')
        .skip(1)
        .map(|p| p.split_once('=').expect("a pair"))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn decode_inverts_encode(settings in prop::collection::vec(setting(), 0..24)) {
        let s = scenario_of(&settings);
        let link = link::encode(&s);
        let back = link::decode(&link);
        prop_assert_eq!(back.as_ref(), Ok(&s), "{}", link);
        let back = back.expect("checked above");
        // Bit for bit: encode writes every value in its round-trip form.
        prop_assert_eq!(link::encode(&back), link.clone());
        for spec in PARAMS {
            prop_assert_eq!(
                s.number(spec.key).map(f64::to_bits),
                back.number(spec.key).map(f64::to_bits)
            );
        }
        prop_assert!(link::plant_steps_bound(&back) <= MAX_PLANT_STEPS);
    }

    #[test]
    fn encode_lists_only_changes_in_table_order(
        settings in prop::collection::vec(setting(), 0..24)
    ) {
        let s = scenario_of(&settings);
        let link = link::encode(&s);
        let defaults = Scenario::default();
        let mut last_row = None;
        for (key, value) in pairs(&link) {
            let row = PARAMS.iter().position(|p| p.key == key).expect("a table key");
            prop_assert!(last_row < Some(row), "{} out of order in {}", key, link);
            last_row = Some(row);
            prop_assert_ne!(s.value_text(key), defaults.value_text(key));
            prop_assert_eq!(s.value_text(key), Some(value.to_string()));
        }
        let changed = PARAMS
            .iter()
            .filter(|p| s.value_text(p.key) != defaults.value_text(p.key))
            .count();
        prop_assert_eq!(pairs(&link).len(), changed);
    }

    #[test]
    fn any_order_of_pairs_gives_the_canonical_link(
        shuffled in prop::collection::vec(setting(), 0..24)
            .prop_map(|settings| link::encode(&scenario_of(&settings)))
            .prop_flat_map(|link| {
                let pairs: Vec<String> =
                    pairs(&link).iter().map(|(k, v)| format!("{k}={v}")).collect();
                (Just(link), Just(pairs).prop_shuffle())
            })
    ) {
        let (canonical, pairs) = shuffled;
        let link = format!("#v=3&{}", pairs.join("&"));
        let s = link::decode(&link).expect("a valid link");
        prop_assert_eq!(link::encode(&s), canonical);
    }
}

#[test]
fn the_table_i_example_reads_as_documented() {
    let s = link::decode("v=3&phi_deg=360&ctrl=pid").expect("a valid link");
    let mut expected = Scenario::default();
    expected.set("phi_deg", "360").expect("valid");
    expected.set("ctrl", "pid").expect("valid");
    assert_eq!(s, expected);
    assert_eq!(link::encode(&s), "v=3&phi_deg=360&ctrl=pid");
}

#[test]
fn old_links_keep_their_meaning_and_are_rewritten_as_version_3() {
    for (version, table) in [("1", V1_DEFAULTS), ("2", V2_DEFAULTS)] {
        let old = link::decode(&format!("v={version}&phi_deg=90")).expect("a valid link");
        let mut expected = Scenario::defaults_of(version);
        expected.set("phi_deg", "90").expect("valid");
        assert_eq!(old, expected);
        for (key, text) in table {
            assert_eq!(
                old.value_text(key).as_deref(),
                Some(*text),
                "v={version}: {key}"
            );
        }
        // Written again, it is a v=3 link of the very same scenario, which
        // names every old default that differs from today's.
        let new = link::encode(&old);
        assert!(new.starts_with("v=3&"), "{new}");
        assert_eq!(link::decode(&new), Ok(old));
        for (key, text) in table {
            assert!(new.contains(&format!("&{key}={text}")), "{key} in {new}");
        }
    }
}

#[test]
fn setting_a_default_back_drops_it_from_the_link() {
    let mut s = Scenario::default();
    s.set("l1", "6").expect("valid");
    assert_eq!(link::encode(&s), "v=3&l1=6");
    s.set("l1", "4.0").expect("valid");
    assert_eq!(link::encode(&s), "v=3");
    // −0 is stored as 0, the default of `phi_deg`.
    s.set("phi_deg", "-0").expect("valid");
    assert_eq!(link::encode(&s), "v=3");
}
