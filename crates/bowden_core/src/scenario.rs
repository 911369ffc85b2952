//! A scenario: every input of a run, typed, validated against [`PARAMS`].

use alloc::string::String;
use core::fmt;

use crate::params::{ParamKind, ParamSpec, PARAMS};

/// The units the control and observer laws see their angles in.
///
/// The laws have fractional powers, so `|x|^α` of an angle in degrees is not
/// `180/π` times the same term in radians: one gain set means two different
/// controllers. See `docs/REPRODUCTION.md`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainUnits {
    /// Angles enter the laws in degrees (and velocities in °/s).
    Degrees,
    /// SI throughout.
    Radians,
}

impl GainUnits {
    /// Law units per radian: `180/π` for degrees, `1` for radians.
    pub fn per_rad(self) -> f64 {
        match self {
            Self::Degrees => 180.0 / core::f64::consts::PI,
            Self::Radians => 1.0,
        }
    }
}

/// How the velocity is estimated from the measured angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObserverKind {
    /// Super-twisting observer (15), implicit Euler in closed form.
    StoImplicit,
    /// Super-twisting observer (15), explicit Euler.
    StoExplicit,
    /// Backward difference of the measurement.
    Diff,
}

/// Every input of a run. Build one with [`Scenario::default`] and change it
/// with [`Scenario::set`], which validates against the parameter table.
///
/// ```
/// use bowden_core::Scenario;
/// let mut s = Scenario::default();
/// s.set("ref_deg", "30").unwrap();
/// assert_eq!(s.ref_deg, 30.0);
/// assert!(s.set("ref_deg", "1e9").is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs)] // each field is documented by its row in `PARAMS`
pub struct Scenario {
    pub dur_s: f64,
    pub ref_deg: f64,
    pub l1: f64,
    pub l2: f64,
    pub alpha: f64,
    pub obs: ObserverKind,
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    pub k4: f64,
    pub eps: f64,
    pub gain_units: GainUnits,
    pub h_ms: f64,
}

/// Why a parameter could not be set. The message names the key and what is
/// allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamError {
    /// No parameter has this key.
    UnknownKey {
        /// The key as given.
        key: String,
        /// The closest known key, if any is close.
        suggestion: Option<&'static str>,
    },
    /// The text is not a finite number.
    NotANumber {
        /// The parameter's row.
        spec: &'static ParamSpec,
        /// The text as given.
        text: String,
    },
    /// The number is outside the allowed range.
    OutOfRange {
        /// The parameter's row.
        spec: &'static ParamSpec,
        /// The value as given.
        value: f64,
    },
    /// The name is not one of the options.
    BadChoice {
        /// The parameter's row.
        spec: &'static ParamSpec,
        /// The text as given.
        text: String,
    },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownKey { key, suggestion } => {
                write!(f, "unknown key `{}`", Escaped(key))?;
                if let Some(s) = suggestion {
                    write!(f, " (did you mean `{s}`?)")?;
                }
                Ok(())
            }
            Self::NotANumber { spec, text } => {
                write!(
                    f,
                    "`{}`: `{}` is not a finite number; ",
                    spec.key,
                    Escaped(text)
                )?;
                write_allowed(f, spec)
            }
            Self::OutOfRange { spec, value } => {
                write!(f, "`{}`: {value} is out of range; ", spec.key)?;
                write_allowed(f, spec)
            }
            Self::BadChoice { spec, text } => {
                write!(f, "`{}`: `{}` is not an option; ", spec.key, Escaped(text))?;
                write_allowed(f, spec)
            }
        }
    }
}

fn write_allowed(f: &mut fmt::Formatter<'_>, spec: &ParamSpec) -> fmt::Result {
    match spec.kind {
        ParamKind::Number { min, max, .. } => {
            write!(f, "allowed: {min} to {max}")?;
            if !spec.unit.is_empty() {
                write!(f, " {}", spec.unit)?;
            }
            Ok(())
        }
        ParamKind::Choice { options, .. } => {
            write!(f, "allowed: ")?;
            for (i, o) in options.iter().enumerate() {
                if i > 0 {
                    write!(f, ", ")?;
                }
                write!(f, "{o}")?;
            }
            Ok(())
        }
    }
}

/// Writes user text with control characters escaped and long text cut, so an
/// error message is always one short line.
struct Escaped<'a>(&'a str);

impl fmt::Display for Escaped<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const MAX_CHARS: usize = 40;
        for (i, c) in self.0.chars().enumerate() {
            if i == MAX_CHARS {
                return write!(f, "…");
            }
            if c.is_control() {
                write!(f, "{}", c.escape_default())?;
            } else {
                write!(f, "{c}")?;
            }
        }
        Ok(())
    }
}

impl Default for Scenario {
    /// Every parameter at its default from [`PARAMS`].
    fn default() -> Self {
        let mut s = Scenario {
            dur_s: 0.0,
            ref_deg: 0.0,
            l1: 0.0,
            l2: 0.0,
            alpha: 0.0,
            obs: ObserverKind::StoImplicit,
            k1: 0.0,
            k2: 0.0,
            k3: 0.0,
            k4: 0.0,
            eps: 0.0,
            gain_units: GainUnits::Degrees,
            h_ms: 0.0,
        };
        for spec in PARAMS {
            let applied = match spec.kind {
                ParamKind::Number { default, .. } => s.apply_number(spec.key, default),
                ParamKind::Choice { default, .. } => s.apply_choice(spec.key, default),
            };
            debug_assert!(applied, "PARAMS row `{}` has no Scenario field", spec.key);
        }
        s
    }
}

impl Scenario {
    /// Sets `key` from its text form, validating against the table.
    pub fn set(&mut self, key: &str, text: &str) -> Result<(), ParamError> {
        let Some(spec) = ParamSpec::find(key) else {
            return Err(ParamError::UnknownKey {
                key: key.into(),
                suggestion: suggest(key),
            });
        };
        match spec.kind {
            ParamKind::Number { min, max, .. } => {
                let value: f64 = text
                    .trim()
                    .parse()
                    .ok()
                    .filter(|v: &f64| v.is_finite())
                    .ok_or_else(|| ParamError::NotANumber {
                        spec,
                        text: text.into(),
                    })?;
                if !(min..=max).contains(&value) {
                    return Err(ParamError::OutOfRange { spec, value });
                }
                self.apply_number(key, value);
            }
            ParamKind::Choice { options, .. } => {
                let Some(option) = options.iter().find(|o| **o == text) else {
                    return Err(ParamError::BadChoice {
                        spec,
                        text: text.into(),
                    });
                };
                self.apply_choice(key, option);
            }
        }
        Ok(())
    }

    /// The value of a numeric parameter, or `None` for an unknown or choice key.
    pub fn number(&self, key: &str) -> Option<f64> {
        Some(match key {
            "dur_s" => self.dur_s,
            "ref_deg" => self.ref_deg,
            "l1" => self.l1,
            "l2" => self.l2,
            "alpha" => self.alpha,
            "k1" => self.k1,
            "k2" => self.k2,
            "k3" => self.k3,
            "k4" => self.k4,
            "eps" => self.eps,
            "h_ms" => self.h_ms,
            _ => return None,
        })
    }

    /// The value of a choice parameter, or `None` for an unknown or numeric key.
    pub fn choice(&self, key: &str) -> Option<&'static str> {
        Some(match key {
            "obs" => match self.obs {
                ObserverKind::StoImplicit => "sto_implicit",
                ObserverKind::StoExplicit => "sto_explicit",
                ObserverKind::Diff => "diff",
            },
            "gain_units" => match self.gain_units {
                GainUnits::Degrees => "deg",
                GainUnits::Radians => "rad",
            },
            _ => return None,
        })
    }

    /// The control period h in seconds.
    pub fn h_secs(&self) -> f64 {
        self.h_ms * 1e-3
    }

    fn apply_number(&mut self, key: &str, value: f64) -> bool {
        let field = match key {
            "dur_s" => &mut self.dur_s,
            "ref_deg" => &mut self.ref_deg,
            "l1" => &mut self.l1,
            "l2" => &mut self.l2,
            "alpha" => &mut self.alpha,
            "k1" => &mut self.k1,
            "k2" => &mut self.k2,
            "k3" => &mut self.k3,
            "k4" => &mut self.k4,
            "eps" => &mut self.eps,
            "h_ms" => &mut self.h_ms,
            _ => return false,
        };
        *field = value;
        true
    }

    fn apply_choice(&mut self, key: &str, option: &str) -> bool {
        match (key, option) {
            ("obs", "sto_implicit") => self.obs = ObserverKind::StoImplicit,
            ("obs", "sto_explicit") => self.obs = ObserverKind::StoExplicit,
            ("obs", "diff") => self.obs = ObserverKind::Diff,
            ("gain_units", "deg") => self.gain_units = GainUnits::Degrees,
            ("gain_units", "rad") => self.gain_units = GainUnits::Radians,
            _ => return false,
        }
        true
    }
}

/// The known key closest to `key` by edit distance, if it is close enough to
/// be a plausible typo.
fn suggest(key: &str) -> Option<&'static str> {
    PARAMS
        .iter()
        .map(|p| (edit_distance(key, p.key), p.key))
        .filter(|(d, k)| *d <= 2.max(k.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

/// Levenshtein distance over chars, with a cap on the input length so that a
/// hostile key cannot cost more than a few microseconds.
fn edit_distance(a: &str, b: &str) -> usize {
    const MAX_CHARS: usize = 64;
    let a: alloc::vec::Vec<char> = a.chars().take(MAX_CHARS).collect();
    let b: alloc::vec::Vec<char> = b.chars().take(MAX_CHARS).collect();
    let mut prev: alloc::vec::Vec<usize> = (0..=b.len()).collect();
    let mut cur = alloc::vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        core::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_row_maps_to_a_field() {
        let s = Scenario::default();
        for spec in PARAMS {
            match spec.kind {
                ParamKind::Number { default, .. } => {
                    assert_eq!(s.number(spec.key), Some(default), "{}", spec.key)
                }
                ParamKind::Choice { default, options } => {
                    assert_eq!(s.choice(spec.key), Some(default), "{}", spec.key);
                    for o in options {
                        let mut t = s.clone();
                        t.set(spec.key, o).unwrap();
                        assert_eq!(t.choice(spec.key), Some(*o));
                    }
                }
            }
        }
    }

    #[test]
    fn typo_gets_a_suggestion() {
        let err = Scenario::default().set("alpah", "0.5").unwrap_err();
        assert_eq!(
            alloc::format!("{err}"),
            "unknown key `alpah` (did you mean `alpha`?)"
        );
    }

    #[test]
    fn out_of_range_names_the_range() {
        let err = Scenario::default().set("h_ms", "0.01").unwrap_err();
        assert_eq!(
            alloc::format!("{err}"),
            "`h_ms`: 0.01 is out of range; allowed: 0.1 to 50 ms"
        );
    }

    #[test]
    fn nan_and_infinity_are_not_numbers() {
        for text in ["NaN", "inf", "-infinity", "", "4x"] {
            let err = Scenario::default().set("l1", text).unwrap_err();
            assert!(matches!(err, ParamError::NotANumber { .. }), "{text}");
        }
    }

    #[test]
    fn bad_choice_lists_the_options() {
        let err = Scenario::default().set("obs", "kalman").unwrap_err();
        assert_eq!(
            alloc::format!("{err}"),
            "`obs`: `kalman` is not an option; allowed: sto_implicit, sto_explicit, diff"
        );
    }
}
