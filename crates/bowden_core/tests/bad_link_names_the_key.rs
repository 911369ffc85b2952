//! A bad link gets a one-line message that names the key and what is allowed,
//! and the page's lenient decoder keeps every good pair.

use bowden_core::link::{self, LinkError, MAX_LINK_BYTES, MAX_PAIRS};
use bowden_core::{ParamError, Scenario};

/// The strict decoder's message for `link`.
fn message(link: &str) -> String {
    match link::decode(link) {
        Ok(s) => panic!("`{link}` decoded to {s:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unknown_key_suggests_the_closest() {
    assert_eq!(
        message("v=1&phi_dg=90"),
        "unknown key `phi_dg` (did you mean `phi_deg`?)"
    );
    assert_eq!(message("v=1&colour=red"), "unknown key `colour`");
}

#[test]
fn nan_and_infinity_are_not_numbers() {
    assert_eq!(
        message("v=1&mu=NaN"),
        "`mu`: `NaN` is not a finite number; allowed: 0 to 1"
    );
    assert_eq!(
        message("v=1&phi_deg=inf"),
        "`phi_deg`: `inf` is not a finite number; allowed: 0 to 720 deg"
    );
    assert_eq!(
        message("v=1&dur_s=-infinity"),
        "`dur_s`: `-infinity` is not a finite number; allowed: 0.05 to 60 s"
    );
    assert_eq!(
        message("v=1&l1="),
        "`l1`: `` is not a finite number; allowed: 0 to 1000"
    );
}

#[test]
fn out_of_range_shows_the_range_and_unit() {
    assert_eq!(
        message("v=1&phi_deg=800"),
        "`phi_deg`: 800 is out of range; allowed: 0 to 720 deg"
    );
    assert_eq!(
        message("v=1&dur_s=3600"),
        "`dur_s`: 3600 is out of range; allowed: 0.05 to 60 s"
    );
    assert_eq!(
        message("v=1&seed=1.5"),
        "`seed`: 1.5 is out of range; allowed: whole numbers 0 to 4294967295"
    );
}

#[test]
fn bad_choice_lists_the_options() {
    assert_eq!(
        message("v=1&ctrl=lqr"),
        "`ctrl`: `lqr` is not an option; allowed: twisting, pid, adaptive"
    );
    // Choices are exact: no case folding, no trimming.
    assert_eq!(
        message("v=1&ctrl=PID"),
        "`ctrl`: `PID` is not an option; allowed: twisting, pid, adaptive"
    );
}

#[test]
fn duplicate_key_is_named() {
    assert_eq!(
        message("v=1&phi_deg=90&phi_deg=180"),
        "`phi_deg` appears more than once; allowed: each key once"
    );
    assert_eq!(
        message("v=1&v=1"),
        "`v` appears more than once; allowed: each key once"
    );
    // A key is spent even when its first value was bad.
    let (_, errors) = link::decode_lenient("v=1&phi_deg=x&phi_deg=90");
    assert_eq!(errors.len(), 2);
    assert_eq!(
        errors[1],
        LinkError::DuplicateKey { key: "phi_deg" },
        "{errors:?}"
    );
}

#[test]
fn missing_version_says_which_version_this_build_reads() {
    assert_eq!(
        message("phi_deg=90"),
        "the link starts with `phi_deg=90`, not a version; allowed: `v=3` first (this build reads v=1, v=2 and v=3)"
    );
    assert_eq!(
        message("phi_deg=90&v=1"),
        "the link starts with `phi_deg=90`, not a version; allowed: `v=3` first (this build reads v=1, v=2 and v=3)"
    );
    assert_eq!(
        message("v"),
        "the link starts with `v`, not a version; allowed: `v=3` first (this build reads v=1, v=2 and v=3)"
    );
}

#[test]
fn other_versions_are_refused() {
    assert_eq!(
        message("v=4&phi_deg=90"),
        "`v`: link version `4` is not supported; this build reads v=1, v=2 and v=3"
    );
    assert_eq!(
        message("#v=01"),
        "`v`: link version `01` is not supported; this build reads v=1, v=2 and v=3"
    );
}

#[test]
fn pair_without_equals_or_key_is_named() {
    assert_eq!(
        message("v=1&phi_deg90"),
        "`phi_deg90` has no `=`; allowed: `key=value` pairs joined by `&`"
    );
    assert_eq!(
        message("v=1&=90"),
        "`=90` has an empty key; allowed: `key=value` pairs joined by `&`"
    );
}

#[test]
fn whole_url_is_read_after_the_first_hash() {
    let s = link::decode("http://127.0.0.1:8000/index.html?x=1#v=1&phi_deg=360&ctrl=pid")
        .expect("a valid URL");
    assert_eq!((s.phi_deg, s.choice("ctrl")), (360.0, Some("pid")));
    // The leading `#` of a bare fragment is optional.
    assert_eq!(
        link::decode("#v=1&phi_deg=360"),
        link::decode("v=1&phi_deg=360")
    );
    // A second `#` is part of the fragment, so it is a bad value.
    assert_eq!(
        message("x/#v=1&ctrl=pid#top"),
        "`ctrl`: `pid#top` is not an option; allowed: twisting, pid, adaptive"
    );
}

#[test]
fn keys_and_values_are_percent_decoded() {
    let s = link::decode("v=1&phi%5Fdeg=9%30&exp=%73ine&ref_deg=1%2E5").expect("valid escapes");
    assert_eq!((s.phi_deg, s.ref_deg), (90.0, 1.5));
    assert_eq!(s.choice("exp"), Some("sine"));
    // `+` is a plus, not a space.
    assert_eq!(
        message("v=1&ctrl=p+id"),
        "`ctrl`: `p+id` is not an option; allowed: twisting, pid, adaptive"
    );
    assert_eq!(
        message("v=1&exp=%20sine"),
        "`exp`: ` sine` is not an option; allowed: step, sine, sweep, ident"
    );
}

#[test]
fn bad_percent_encoding_is_named() {
    assert_eq!(
        message("v=1&phi_deg=9%G0"),
        "`9%G0` has a `%` without two hex digits after it; allowed: escapes such as `%2E`"
    );
    assert_eq!(
        message("v=1&phi_deg%=90"),
        "`phi_deg%` has a `%` without two hex digits after it; allowed: escapes such as `%2E`"
    );
    assert_eq!(
        message("v=1&ctrl=%FF"),
        "`%FF` does not percent-decode to UTF-8 text; allowed: percent-encoded UTF-8"
    );
}

#[test]
fn empty_links_give_the_defaults() {
    for empty in [
        "",
        "#",
        "v=3",
        "#v=3",
        "v=3&",
        "&v=3&&",
        "http://x/#",
        "  v=3\n",
    ] {
        assert_eq!(link::decode(empty), Ok(Scenario::default()), "{empty:?}");
        assert_eq!(
            link::decode_lenient(empty),
            (Scenario::default(), vec![]),
            "{empty:?}"
        );
    }
    // A bare v=1 is the version-1 defaults, which are not today's.
    for old in ["v=1", "#v=1&", "  v=1\n"] {
        assert_eq!(link::decode(old), Ok(Scenario::defaults_of("1")), "{old:?}");
    }
    assert_ne!(Scenario::defaults_of("1"), Scenario::default());
}

#[test]
fn oversized_links_are_refused_before_parsing() {
    let long = format!("v=1&{}", "x".repeat(MAX_LINK_BYTES));
    assert_eq!(
        message(&long),
        format!(
            "the link is {} bytes long; allowed: at most {MAX_LINK_BYTES} bytes",
            MAX_LINK_BYTES + 4
        )
    );
    let many = format!("v=1{}", "&a=1".repeat(MAX_PAIRS));
    assert_eq!(
        message(&many),
        format!(
            "the link has {} pairs; allowed: at most {MAX_PAIRS} `key=value` pairs",
            MAX_PAIRS + 1
        )
    );
    // The page gets the defaults and the one error.
    let (s, errors) = link::decode_lenient(&many);
    assert_eq!(s, Scenario::default());
    assert_eq!(
        errors,
        vec![LinkError::TooManyPairs {
            pairs: MAX_PAIRS + 1
        }]
    );
}

#[test]
fn hostile_text_stays_one_short_line() {
    let junk = "\n\r\u{2028}\u{202e}\u{7}".repeat(1000);
    let links = [
        format!("{junk}=1"),
        format!("v={junk}"),
        format!("v=1&{junk}"),
        format!("v=1&={junk}"),
        format!("v=1&{junk}%=1"),
        format!("v=1&ctrl={junk}"),
        format!("v=1&mu={junk}"),
        format!("v=1&{}=1", "k".repeat(5000)),
    ];
    for link in &links {
        let Err(err) = link::decode(link) else {
            panic!("{link:?} decoded");
        };
        let msg = err.to_string();
        assert!(msg.chars().count() < 500, "{msg}");
        assert!(!msg.chars().any(char::is_control), "{msg:?}");
        // The table's own messages (scenario.rs) escape control characters
        // only; the link's also escape line separators and bidi overrides.
        if !matches!(err, LinkError::Param(_)) {
            assert!(!msg.contains(['\u{2028}', '\u{202e}']), "{msg:?}");
        }
    }
}

#[test]
fn lenient_decoding_keeps_the_good_pairs() {
    let (s, errors) =
        link::decode_lenient("#v=2&phi_deg=90&phi_dg=1&mu=NaN&ctrl=pid&obs=kalman&l1=6&junk");
    // On top of the version's own defaults, as the strict reader reads it.
    let mut expected = Scenario::defaults_of("2");
    for (key, text) in [("phi_deg", "90"), ("ctrl", "pid"), ("l1", "6")] {
        expected.set(key, text).expect("a valid setting");
    }
    assert_eq!(s, expected);
    let messages: Vec<String> = errors.iter().map(ToString::to_string).collect();
    assert_eq!(
        messages,
        [
            "unknown key `phi_dg` (did you mean `phi_deg`?)",
            "`mu`: `NaN` is not a finite number; allowed: 0 to 1",
            "`obs`: `kalman` is not an option; allowed: sto_implicit, sto_explicit, diff",
            "`junk` has no `=`; allowed: `key=value` pairs joined by `&`",
        ]
    );
    // The strict decoder stops at the first of them.
    assert_eq!(
        link::decode("#v=2&phi_deg=90&phi_dg=1&mu=NaN"),
        Err(errors[0].clone())
    );
    assert!(matches!(
        errors[0],
        LinkError::Param(ParamError::UnknownKey { .. })
    ));
}

#[test]
fn lenient_decoding_of_a_bad_version_gives_the_defaults() {
    for (bad, error) in [
        (
            "v=4&phi_deg=90",
            LinkError::UnsupportedVersion { found: "4".into() },
        ),
        (
            "phi_deg=90&v=1",
            LinkError::MissingVersion {
                first: "phi_deg=90".into(),
            },
        ),
    ] {
        assert_eq!(
            link::decode_lenient(bad),
            (Scenario::default(), vec![error]),
            "{bad}"
        );
    }
}
