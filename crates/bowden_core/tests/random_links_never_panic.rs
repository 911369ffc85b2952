//! Whatever a link holds, decoding it returns: no panic, a one-line message,
//! and from the lenient decoder a scenario whose every value is in range.
#![cfg(not(target_arch = "wasm32"))]

use bowden_core::link::{self, MAX_LINK_BYTES, MAX_PAIRS};
use bowden_core::{ParamKind, Scenario, PARAMS};
use proptest::prelude::*;

/// Checks everything both decoders promise for `link`.
fn check(link: &str) -> Result<(), TestCaseError> {
    let strict = link::decode(link);
    let (s, errors) = link::decode_lenient(link);
    in_range(&s)?;
    match &strict {
        Ok(strict) => {
            prop_assert_eq!(strict, &s);
            prop_assert!(errors.is_empty(), "{:?}", errors);
        }
        // The strict decoder stops at the first error the lenient one finds.
        Err(e) => prop_assert_eq!(errors.first(), Some(e)),
    }
    prop_assert!(errors.len() <= MAX_PAIRS);
    for e in &errors {
        let msg = e.to_string();
        prop_assert!(msg.chars().count() < 500, "{}", msg);
        prop_assert!(!msg.chars().any(char::is_control), "{:?}", msg);
    }
    Ok(())
}

fn in_range(s: &Scenario) -> Result<(), TestCaseError> {
    for spec in PARAMS {
        match spec.kind {
            ParamKind::Number {
                min, max, integer, ..
            } => {
                let v = s.number(spec.key).expect("a numeric row");
                prop_assert!((min..=max).contains(&v), "{} = {}", spec.key, v);
                prop_assert!(!integer || v.fract() == 0.0, "{} = {}", spec.key, v);
            }
            ParamKind::Choice { options, .. } => {
                let c = s.choice(spec.key).expect("a choice row");
                prop_assert!(options.contains(&c), "{} = {}", spec.key, c);
            }
        }
    }
    Ok(())
}

/// A key: one from the table, a near miss, `v`, or noise.
fn key() -> impl Strategy<Value = String> {
    let table = prop::sample::select(PARAMS.iter().map(|p| p.key).collect::<Vec<_>>());
    prop_oneof![
        4 => table.clone().prop_map(String::from),
        1 => table.prop_map(|k| format!("{k}x")),
        1 => Just("v".to_string()),
        1 => "[a-z_%=&#+]{0,12}",
        1 => any::<String>(),
    ]
}

/// A value: a number, an option, a special, a `%` sequence, or noise.
fn value() -> impl Strategy<Value = String> {
    let options: Vec<&str> = PARAMS
        .iter()
        .filter_map(|p| match p.kind {
            ParamKind::Choice { options, .. } => Some(options),
            ParamKind::Number { .. } => None,
        })
        .flatten()
        .copied()
        .collect();
    prop_oneof![
        3 => any::<f64>().prop_map(|v| format!("{v}")),
        2 => (-1e3..1e3f64).prop_map(|v| format!("{v}")),
        2 => prop::sample::select(options).prop_map(String::from),
        1 => prop::sample::select(vec!["NaN", "inf", "-inf", "1e999", "-0", "+5", " 5 ", "", "0x10", "1_000"])
            .prop_map(String::from),
        2 => "(%[0-9A-Fa-f]{0,2}|%[G-Zg-z%]|[0-9.e+-])*",
        1 => any::<String>(),
    ]
}

/// A link: an optional URL before `#`, a version, and random pairs, some
/// without `=`, joined by `&` or `&&`.
fn structured_link() -> impl Strategy<Value = String> {
    let version = prop_oneof![
        6 => Just("v=1"),
        1 => Just("v=2"),
        1 => Just(""),
        1 => Just("v"),
    ];
    let url = prop_oneof![Just(""), Just("#"), Just("http://127.0.0.1:8000/?a=b#")];
    let pair =
        (key(), value(), any::<bool>()).prop_map(
            |(k, v, equals)| {
                if equals {
                    format!("{k}={v}")
                } else {
                    k + &v
                }
            },
        );
    (url, version, prop::collection::vec(pair, 0..40)).prop_map(|(url, version, pairs)| {
        let mut link = format!("{url}{version}");
        for p in pairs {
            link.push('&');
            link.push_str(&p);
        }
        link
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn arbitrary_strings_never_panic(link in any::<String>()) {
        check(&link)?;
        check(&format!("v=1&{link}"))?;
    }

    #[test]
    fn structured_garbage_never_panics(link in structured_link()) {
        check(&link)?;
    }

    #[test]
    fn random_bytes_percent_encoded_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..64)) {
        let escaped: String = bytes.iter().map(|b| format!("%{b:02X}")).collect();
        check(&format!("v=1&{escaped}={escaped}"))?;
        check(&format!("v=1&ctrl={escaped}"))?;
    }
}

#[test]
fn huge_links_never_panic() {
    let unknown = "k".repeat(100);
    let links = [
        "x".repeat(10 * MAX_LINK_BYTES),
        "%".repeat(MAX_LINK_BYTES),
        "&".repeat(MAX_LINK_BYTES),
        "#".repeat(MAX_LINK_BYTES),
        "=".repeat(MAX_LINK_BYTES),
        format!("v=1&phi_deg={}", "9".repeat(MAX_LINK_BYTES - 20)),
        format!("v=1&phi_deg=0.{}", "0".repeat(MAX_LINK_BYTES - 20)),
        format!("v=1{}", format!("&{unknown}=1").repeat(MAX_PAIRS - 1)),
        format!("v=1{}", "&phi_deg=90".repeat(MAX_PAIRS - 1)),
        format!("v=1{}", "&%FF=%FF".repeat(MAX_PAIRS - 1)),
        format!("v=1{}", "&a".repeat(MAX_PAIRS)),
    ];
    for link in &links {
        check(link).unwrap_or_else(|e| panic!("{e}"));
    }
}
