//! Scenario links: a [`Scenario`] as the URL fragment `v=3&key=value&…`.
//!
//! A link lists only the parameters whose value differs from the default, in
//! the canonical order of [`PARAMS`], so equal scenarios have equal links and
//! a link stays short. Because a link omits defaults, each version has its
//! own: a `v=1` link is read on top of the version-1 defaults
//! ([`crate::params::V1_DEFAULTS`]) and a `v=2` link on top of the
//! version-2 ones ([`crate::params::V2_DEFAULTS`]), so each keeps the
//! meaning it had when it was written, and links are written as
//! [`VERSION`]. Keys and values are percent-decoded (`%2E` is `.`; `+`
//! stays a plus, it is not a space). Every key and range comes from
//! [`PARAMS`]: a new row is a new link key, with nothing to add here.
//!
//! [`decode`] is strict, for the CLI: the first bad pair is the error.
//! [`decode_lenient`] is for the page: it keeps every good pair, leaves each
//! bad one at its default and reports them all. Both are cheap on any input:
//! [`MAX_LINK_BYTES`] and [`MAX_PAIRS`] cap the work, and the table's ranges
//! cap the run a link can ask for ([`MAX_PLANT_STEPS`]). The format is
//! described for users in `docs/LINKS.md`.

use alloc::borrow::Cow;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use core::fmt;

use percent_encoding::{percent_decode_str, utf8_percent_encode, AsciiSet, NON_ALPHANUMERIC};

use crate::params::PARAMS;
use crate::scenario::{ParamError, Scenario};
use crate::text::Shown;

/// The link format version this build writes: the value of `v`.
pub const VERSION: &str = "3";

/// Every version this build reads, oldest first. Each is read on top of its
/// own defaults ([`Scenario::defaults_of`]).
pub const READ_VERSIONS: [&str; 3] = ["1", "2", "3"];

/// The longest link, in bytes, that [`decode`] reads; longer input is
/// rejected before any parsing.
///
/// It is above the longest link [`encode`] can write: a number's text is at
/// most 327 characters (the shortest round-trip form of a subnormal, such as
/// `5e-324`, written out in full), and a test checks the whole table against
/// this cap.
pub const MAX_LINK_BYTES: usize = 32 * 1024;

/// The most `key=value` pairs, the version included, that [`decode`] reads.
/// A canonical link has at most one pair per row of [`PARAMS`] plus `v`.
pub const MAX_PAIRS: usize = 256;

/// The most plant sub-steps a run of any scenario a link can express takes.
///
/// The table bounds the duration (`dur_s` ≤ 60 s) and the steps
/// (`h_ms` ≥ 0.1 ms, `plant_dt_ms` ≥ 0.01 ms), so the worst case is about
/// 60 s / 0.01 ms = 6 × 10⁶ sub-steps. Rounding to whole control periods and
/// to whole sub-steps per period adds at most one of each, which
/// [`plant_steps_bound`] counts: at most 6.6 × 10⁶. A test computes this from
/// [`PARAMS`], so widening a range there fails it rather than letting a link
/// hang the page.
pub const MAX_PLANT_STEPS: f64 = 6.7e6;

/// An upper bound on the plant sub-steps of a run of `scenario`, whatever the
/// rounding: `(dur / h + 1) · (h / plant_dt + 1)`.
///
/// ```
/// use bowden_core::{link, Scenario};
/// // 3 s of 5 ms periods in 0.1 ms sub-steps: about 600 × 50.
/// let steps = link::plant_steps_bound(&Scenario::default());
/// assert!(steps < 31_000.0);
/// assert!(steps <= link::MAX_PLANT_STEPS);
/// ```
pub fn plant_steps_bound(scenario: &Scenario) -> f64 {
    let periods = scenario.dur_s * 1e3 / scenario.h_ms;
    let substeps = scenario.h_ms / scenario.plant_dt_ms;
    (periods + 1.0) * (substeps + 1.0)
}

/// Why a link could not be read. Each message is one short line that names
/// the key or the pair and says what is allowed; user text in it is escaped
/// and cut.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkError {
    /// The link is longer than [`MAX_LINK_BYTES`].
    TooLong {
        /// Its length in bytes.
        bytes: usize,
    },
    /// The link has more than [`MAX_PAIRS`] pairs.
    TooManyPairs {
        /// How many it has.
        pairs: usize,
    },
    /// The first pair is not `v=…`.
    MissingVersion {
        /// The first pair as given.
        first: String,
    },
    /// `v` is not one of [`READ_VERSIONS`].
    UnsupportedVersion {
        /// The version as given.
        found: String,
    },
    /// A pair has no `=`.
    MissingEquals {
        /// The pair as given.
        pair: String,
    },
    /// A pair's key is empty, as in `=90`.
    EmptyKey {
        /// The pair as given.
        pair: String,
    },
    /// A key appears more than once.
    DuplicateKey {
        /// The key.
        key: &'static str,
    },
    /// A `%` is not followed by two hex digits.
    BadPercent {
        /// The key or value as given.
        text: String,
    },
    /// The percent-decoded bytes are not UTF-8.
    NotUtf8 {
        /// The key or value as given.
        text: String,
    },
    /// The parameter table rejected the pair: an unknown key, a value that is
    /// not a finite number, out of range, or not an option.
    Param(ParamError),
}

impl fmt::Display for LinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const PAIRS: &str = "allowed: `key=value` pairs joined by `&`";
        match self {
            Self::TooLong { bytes } => write!(
                f,
                "the link is {bytes} bytes long; allowed: at most {MAX_LINK_BYTES} bytes"
            ),
            Self::TooManyPairs { pairs } => write!(
                f,
                "the link has {pairs} pairs; allowed: at most {MAX_PAIRS} `key=value` pairs"
            ),
            Self::MissingVersion { first } => write!(
                f,
                "the link starts with `{}`, not a version; allowed: `v={VERSION}` first (this build reads v=1, v=2 and v=3)",
                Shown(first)
            ),
            Self::UnsupportedVersion { found } => write!(
                f,
                "`v`: link version `{}` is not supported; this build reads v=1, v=2 and v=3",
                Shown(found)
            ),
            Self::MissingEquals { pair } => write!(f, "`{}` has no `=`; {PAIRS}", Shown(pair)),
            Self::EmptyKey { pair } => write!(f, "`{}` has an empty key; {PAIRS}", Shown(pair)),
            Self::DuplicateKey { key } => {
                write!(f, "`{key}` appears more than once; allowed: each key once")
            }
            Self::BadPercent { text } => write!(
                f,
                "`{}` has a `%` without two hex digits after it; allowed: escapes such as `%2E`",
                Shown(text)
            ),
            Self::NotUtf8 { text } => write!(
                f,
                "`{}` does not percent-decode to UTF-8 text; allowed: percent-encoded UTF-8",
                Shown(text)
            ),
            Self::Param(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for LinkError {}

impl From<ParamError> for LinkError {
    fn from(e: ParamError) -> Self {
        Self::Param(e)
    }
}

/// The link of `scenario`: `v=3`, then `key=value` for each parameter whose
/// value differs from the default (bit for bit), in [`PARAMS`] order, with
/// values in their shortest round-trip form ([`Scenario::value_text`]).
///
/// [`decode`] reads it back to an equal scenario for any scenario built with
/// [`Scenario::set`] or [`decode`]. A field assigned by hand outside its range
/// is written as it is, and [`decode`] then rejects it.
///
/// ```
/// use bowden_core::{link, Scenario};
///
/// assert_eq!(link::encode(&Scenario::default()), "v=3");
///
/// let mut s = Scenario::default();
/// s.set("ctrl", "pid").unwrap();
/// s.set("phi_deg", "360").unwrap();
/// // Canonical order is the table's, whatever order the keys were set in.
/// assert_eq!(link::encode(&s), "v=3&phi_deg=360&ctrl=pid");
/// ```
pub fn encode(scenario: &Scenario) -> String {
    let defaults = Scenario::default();
    let mut link = String::from("v=");
    link.push_str(VERSION);
    for spec in PARAMS {
        if same_value(scenario, &defaults, spec.key) {
            continue;
        }
        let Some(text) = scenario.value_text(spec.key) else {
            continue;
        };
        link.push('&');
        link.extend(utf8_percent_encode(spec.key, UNRESERVED));
        link.push('=');
        link.extend(utf8_percent_encode(&text, UNRESERVED));
    }
    link
}

/// The scenario of `link`, or the first reason it is not a valid link.
///
/// `link` is a whole URL (what follows its first `#` is read), or just the
/// fragment, with or without the `#`. Empty input, `#` and `v=3` give the
/// defaults; `v=1` and `v=2` give their versions' defaults, so that an old link keeps
/// its meaning. Keys may come in any order; each at most once. Empty pairs
/// (as in a trailing `&`) are skipped.
///
/// ```
/// use bowden_core::link;
///
/// let s = link::decode("http://127.0.0.1:8000/#v=3&phi_deg=360&ctrl=pid").unwrap();
/// assert_eq!(s.phi_deg, 360.0);
/// assert_eq!(s.choice("ctrl"), Some("pid"));
///
/// let err = link::decode("#v=3&phi_dg=90").unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "unknown key `phi_dg` (did you mean `phi_deg`?)"
/// );
/// ```
pub fn decode(link: &str) -> Result<Scenario, LinkError> {
    decode_with(link, Err)
}

/// The scenario of `link` with every good pair applied and every bad one left
/// at its default, and all the errors, in link order: for the page, which
/// shows what it could read and lists the rest.
///
/// A link that breaks a limit, or whose version is missing or not one of
/// [`READ_VERSIONS`], gives the defaults and that one error: its pairs may
/// mean something else. Every value in the result is within its [`PARAMS`] range.
///
/// ```
/// use bowden_core::link;
///
/// let (s, errors) = link::decode_lenient("#v=3&phi_deg=90&mu=NaN&ctrl=lqr&l1=6");
/// assert_eq!((s.phi_deg, s.l1), (90.0, 6.0));
/// assert_eq!((s.mu, s.choice("ctrl")), (0.1, Some("twisting")));
/// assert_eq!(errors.len(), 2);
/// assert_eq!(
///     errors[1].to_string(),
///     "`ctrl`: `lqr` is not an option; allowed: twisting, pid, adaptive"
/// );
/// ```
pub fn decode_lenient(link: &str) -> (Scenario, Vec<LinkError>) {
    let mut errors = Vec::new();
    let result = decode_with(link, |e| {
        errors.push(e);
        Ok(())
    });
    match result {
        Ok(scenario) => (scenario, errors),
        Err(e) => {
            errors.push(e);
            (Scenario::default(), errors)
        }
    }
}

/// The one decoder behind [`decode`] and [`decode_lenient`]. A bad pair goes
/// to `on_pair_error`, which stops the decoding by returning the error or
/// skips the pair by returning `Ok`. A broken limit or version always stops.
fn decode_with(
    link: &str,
    mut on_pair_error: impl FnMut(LinkError) -> Result<(), LinkError>,
) -> Result<Scenario, LinkError> {
    if link.len() > MAX_LINK_BYTES {
        return Err(LinkError::TooLong { bytes: link.len() });
    }
    let link = link.trim();
    let fragment = link.split_once('#').map_or(link, |(_, f)| f);
    let mut pairs = fragment.split('&').filter(|p| !p.is_empty());
    let count = pairs.clone().count();
    if count > MAX_PAIRS {
        return Err(LinkError::TooManyPairs { pairs: count });
    }

    let Some(first) = pairs.next() else {
        return Ok(Scenario::default());
    };
    let mut scenario = Scenario::defaults_of(check_version(first)?);
    let mut seen = vec![false; PARAMS.len()];
    for pair in pairs {
        if let Err(e) = apply_pair(&mut scenario, &mut seen, pair) {
            on_pair_error(e)?;
        }
    }
    Ok(scenario)
}

/// The version the first pair names, if this build reads it.
fn check_version(first: &str) -> Result<&'static str, LinkError> {
    match split_pair(first) {
        Ok((key, value)) if key == "v" => READ_VERSIONS
            .into_iter()
            .find(|v| *v == value)
            .ok_or_else(|| LinkError::UnsupportedVersion {
                found: value.into_owned(),
            }),
        _ => Err(LinkError::MissingVersion {
            first: first.into(),
        }),
    }
}

/// Applies one pair; on error `scenario` is unchanged. `seen` marks the rows
/// of [`PARAMS`] already given, so a repeated key is an error even when its
/// first value was bad.
fn apply_pair(scenario: &mut Scenario, seen: &mut [bool], pair: &str) -> Result<(), LinkError> {
    let (key, value) = split_pair(pair)?;
    if key == "v" {
        return Err(LinkError::DuplicateKey { key: "v" });
    }
    let row = PARAMS
        .iter()
        .zip(seen.iter_mut())
        .find(|(p, _)| p.key == key);
    if let Some((spec, seen)) = row {
        if core::mem::replace(seen, true) {
            return Err(LinkError::DuplicateKey { key: spec.key });
        }
    }
    Ok(scenario.set(&key, &value)?)
}

/// Splits `key=value` at its first `=` and percent-decodes both halves.
fn split_pair(pair: &str) -> Result<(Cow<'_, str>, Cow<'_, str>), LinkError> {
    let Some((key, value)) = pair.split_once('=') else {
        return Err(LinkError::MissingEquals { pair: pair.into() });
    };
    let key = percent_decode(key)?;
    if key.is_empty() {
        return Err(LinkError::EmptyKey { pair: pair.into() });
    }
    Ok((key, percent_decode(value)?))
}

fn percent_decode(text: &str) -> Result<Cow<'_, str>, LinkError> {
    // The crate passes a malformed escape through as it is; in a link that is
    // a typo, so it is an error here.
    let bytes = text.as_bytes();
    let well_formed = text.match_indices('%').all(|(i, _)| {
        bytes
            .get(i + 1..i + 3)
            .is_some_and(|hex| hex.iter().all(u8::is_ascii_hexdigit))
    });
    if !well_formed {
        return Err(LinkError::BadPercent { text: text.into() });
    }
    percent_decode_str(text)
        .decode_utf8()
        .map_err(|_| LinkError::NotUtf8 { text: text.into() })
}

/// RFC 3986's unreserved characters stay as they are; everything else is
/// percent-encoded. The table's keys, options and numbers are all unreserved,
/// so in practice [`encode`] escapes nothing.
const UNRESERVED: &AsciiSet = &NON_ALPHANUMERIC
    .remove(b'-')
    .remove(b'.')
    .remove(b'_')
    .remove(b'~');

/// Whether `key` has the same value in `a` and `b`, numbers compared bit for
/// bit.
fn same_value(a: &Scenario, b: &Scenario, key: &str) -> bool {
    match (a.number(key), b.number(key)) {
        (Some(x), Some(y)) => x.to_bits() == y.to_bits(),
        _ => a.choice(key) == b.choice(key),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_table_key_is_the_version_key() {
        assert!(PARAMS.iter().all(|p| p.key != "v"));
    }
}
