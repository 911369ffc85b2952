//! What to tune over and how: the options, their text form, and why a tune
//! could not start or finish.

use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use core::fmt;

use crate::params::{ParamKind, ParamSpec};
use crate::scenario::GainUnits;
use crate::text::Shown;

use super::tuner::{Point, ACCEPT};

/// The most points of a `--phi` or `--mu` range.
pub const MAX_POINTS: usize = 16;

/// The most generations.
pub const MAX_GENERATIONS: usize = 200;

/// The most offspring per generation.
pub const MAX_OFFSPRING: usize = 64;

/// What a candidate is scored on at each grid point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// ITAE (20), relative to the base's.
    Itae,
    /// The mean of ITAE (20) and the Joule index (21), each relative to the
    /// base's.
    ItaeJoule,
}

impl Objective {
    /// Every objective, by name, in the order of the variants.
    pub const NAMES: [&'static str; 2] = ["itae", "itae+joule"];

    /// The objective called `text`.
    pub fn parse(text: &str) -> Result<Self, TuneError> {
        choice(
            "--objective",
            text,
            &Self::NAMES,
            [Self::Itae, Self::ItaeJoule],
        )
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// The value of `values` whose name in `names` is `text`, for `flag`.
fn choice<T: Copy, const N: usize>(
    flag: &'static str,
    text: &str,
    names: &'static [&'static str; N],
    values: [T; N],
) -> Result<T, TuneError> {
    names
        .iter()
        .position(|n| *n == text)
        .map(|i| values[i])
        .ok_or_else(|| TuneError::BadChoice {
            flag,
            text: text.into(),
            allowed: names,
        })
}

/// How the grid points' scores make one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Over {
    /// The worst point's score.
    Worst,
    /// The mean of the points' scores.
    Mean,
}

impl Over {
    /// Every aggregate, by name, in the order of the variants.
    pub const NAMES: [&'static str; 2] = ["worst", "mean"];

    /// The aggregate called `text`.
    pub fn parse(text: &str) -> Result<Self, TuneError> {
        choice("--over", text, &Self::NAMES, [Self::Worst, Self::Mean])
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// The gain units called `text` (`rad` or `deg`), for `--units`.
pub fn parse_units(text: &str) -> Result<GainUnits, TuneError> {
    choice(
        "--units",
        text,
        &["rad", "deg"],
        [GainUnits::Radians, GainUnits::Degrees],
    )
}

/// The optimiser's seed from its text, for `--seed`.
pub fn parse_seed(text: &str) -> Result<u64, TuneError> {
    text.trim()
        .parse::<u64>()
        .ok()
        .filter(|s| *s <= u64::from(u32::MAX))
        .ok_or_else(|| TuneError::BadSeed { text: text.into() })
}

/// Why a tune could not start or finish. Each message is one line that
/// names what is wrong and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum TuneError {
    /// A range is not `LO:HI` or `LO:HI:N` with numbers.
    MalformedRange {
        /// The flag, `--phi` or `--mu`.
        flag: &'static str,
        /// The text as given.
        text: String,
    },
    /// A range has no points: `N = 0`, or `LO > HI`.
    EmptyRange {
        /// The flag.
        flag: &'static str,
        /// The text as given.
        text: String,
        /// Why it is empty.
        why: &'static str,
    },
    /// A range has more points than [`MAX_POINTS`], or `LO = HI` with
    /// more than one.
    TooManyPoints {
        /// The flag.
        flag: &'static str,
        /// The text as given.
        text: String,
    },
    /// A range reaches outside the parameter's range in the table.
    OutOfTable {
        /// The flag.
        flag: &'static str,
        /// The text as given.
        text: String,
        /// The parameter.
        key: &'static str,
        /// Its smallest value.
        min: f64,
        /// Its largest value.
        max: f64,
    },
    /// A name that is not one of the options.
    BadChoice {
        /// The flag.
        flag: &'static str,
        /// The text as given.
        text: String,
        /// The options.
        allowed: &'static [&'static str],
    },
    /// The seed is not a whole number within u32.
    BadSeed {
        /// The text as given.
        text: String,
    },
    /// Generations or offspring out of their range.
    BadBudget {
        /// What, `generations` or `offspring`.
        what: &'static str,
        /// The value.
        value: usize,
        /// The smallest allowed.
        min: usize,
        /// The largest allowed.
        max: usize,
    },
    /// The base's observer has no gains k1–k4 to tune.
    NoObserverGains,
    /// No gains within the parameter table pass the gain check over the
    /// range.
    Infeasible {
        /// The first condition that fails, with its numbers.
        condition: String,
        /// λ0 of (19), in the tune's units.
        lambda0: f64,
        /// Where it is largest: φ, deg.
        phi_deg: f64,
        /// And μ.
        mu: f64,
        /// The tune's units.
        units: &'static str,
    },
    /// The tune is over its budget ([`crate::budget`]).
    OverBudget(String),
    /// A step was told a different number of results than it asked for.
    WrongResults {
        /// How many it asked for.
        wanted: usize,
        /// How many it got.
        got: usize,
    },
    /// No candidate was better than the base at every grid point.
    NoImprovement {
        /// The best candidate's worst score (the base's is 1).
        worst_score: f64,
        /// At φ, deg.
        phi_deg: f64,
        /// And μ.
        mu: f64,
        /// Candidates run.
        candidates: usize,
    },
}

impl TuneError {
    /// Whether the input was wrong (exit code 2), rather than the tune
    /// finding nothing better (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, Self::NoImprovement { .. })
    }
}

impl fmt::Display for TuneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let form = "allowed: LO:HI or LO:HI:N, N points from LO to HI";
        match self {
            Self::MalformedRange { flag, text } => {
                write!(f, "{flag}: `{}` is not a range; {form}", Shown(text))
            }
            Self::EmptyRange { flag, text, why } => write!(
                f,
                "{flag}: `{}` is an empty range ({why}); {form}, LO ≤ HI and N ≥ 1",
                Shown(text)
            ),
            Self::TooManyPoints { flag, text } => write!(
                f,
                "{flag}: `{}` has too many points; {form}, 1 ≤ N ≤ {MAX_POINTS}, and N = 1 when LO = HI",
                Shown(text)
            ),
            Self::OutOfTable {
                flag,
                text,
                key,
                min,
                max,
            } => write!(
                f,
                "{flag}: `{}` reaches outside the range of `{key}`; allowed: LO and HI from {min} to {max}",
                Shown(text)
            ),
            Self::BadChoice {
                flag,
                text,
                allowed,
            } => {
                write!(f, "{flag}: `{}` is not an option; allowed: ", Shown(text))?;
                for (i, a) in allowed.iter().enumerate() {
                    let sep = if i == 0 { "" } else { ", " };
                    write!(f, "{sep}{a}")?;
                }
                Ok(())
            }
            Self::BadSeed { text } => write!(
                f,
                "--seed: `{}` is not a whole number; allowed: 0 to {}",
                Shown(text),
                u32::MAX
            ),
            Self::BadBudget {
                what,
                value,
                min,
                max,
            } => write!(f, "--{what}: {value} is out of range; allowed: {min} to {max}"),
            Self::NoObserverGains => write!(
                f,
                "the link's observer is `obs=diff`, which has no gains k1–k4 to tune; allowed: obs=sto_explicit or obs=sto_implicit"
            ),
            Self::Infeasible {
                condition,
                lambda0,
                phi_deg,
                mu,
                units,
            } => write!(
                f,
                "no gains within the parameter table pass the gain check in {units} units over this range: {condition}, with λ0 = {lambda0:.4} (the disturbance bound at {}); allowed: a smaller --phi or --mu range{}",
                Point { phi_deg: *phi_deg, mu: *mu },
                if *units == "deg" { ", or --units rad" } else { "" }
            ),
            Self::OverBudget(message) => write!(f, "{message}"),
            Self::WrongResults { wanted, got } => write!(
                f,
                "{got} results for a step of {wanted} runs; allowed: one per pending run, in order"
            ),
            Self::NoImprovement {
                worst_score,
                phi_deg,
                mu,
                candidates,
            } => write!(
                f,
                "no candidate of {candidates} scored at most {ACCEPT} of the base at every point; the best scored {worst_score:.3} at φ = {phi_deg}°, μ = {mu}; allowed: more --generations, another --seed or a narrower range"
            ),
        }
    }
}

impl core::error::Error for TuneError {}

/// The points of `text`, `LO:HI` (the two ends; one point if LO = HI) or
/// `LO:HI:N` (N evenly spaced points from LO to HI, both included), for
/// `flag`, within the table's range of `key`.
///
/// ```
/// use bowden_core::tune::parse_range;
/// assert_eq!(parse_range("--phi", "phi_deg", "0:360:4").unwrap(), [0.0, 120.0, 240.0, 360.0]);
/// assert_eq!(parse_range("--mu", "mu", "0.1:0.2").unwrap(), [0.1, 0.2]);
/// assert!(parse_range("--phi", "phi_deg", "90:90:0").is_err());
/// ```
pub fn parse_range(
    flag: &'static str,
    key: &'static str,
    text: &str,
) -> Result<Vec<f64>, TuneError> {
    let malformed = || TuneError::MalformedRange {
        flag,
        text: text.into(),
    };
    let parts: Vec<&str> = text.trim().split(':').collect();
    if !(2..=3).contains(&parts.len()) {
        return Err(malformed());
    }
    let number = |p: &str| p.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(lo), Some(hi)) = (number(parts[0]), number(parts[1])) else {
        return Err(malformed());
    };
    let n = match parts.get(2) {
        Some(p) => p.trim().parse::<usize>().map_err(|_| malformed())?,
        None if lo == hi => 1,
        None => 2,
    };
    if n == 0 {
        return Err(TuneError::EmptyRange {
            flag,
            text: text.into(),
            why: "N = 0",
        });
    }
    if lo > hi {
        return Err(TuneError::EmptyRange {
            flag,
            text: text.into(),
            why: "LO > HI",
        });
    }
    if n > MAX_POINTS || (lo == hi && n > 1) {
        return Err(TuneError::TooManyPoints {
            flag,
            text: text.into(),
        });
    }
    if let Some(ParamKind::Number { min, max, .. }) = ParamSpec::find(key).map(|s| s.kind) {
        if lo < min || hi > max {
            return Err(TuneError::OutOfTable {
                flag,
                text: text.into(),
                key,
                min,
                max,
            });
        }
    }
    if n == 1 {
        return Ok(vec![lo]);
    }
    Ok((0..n)
        .map(|i| {
            if i == n - 1 {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect())
}

/// What to tune over and how.
#[derive(Clone, Debug, PartialEq)]
pub struct TuneOptions {
    /// The bending angles, deg.
    pub phis_deg: Vec<f64>,
    /// The friction coefficients; empty: the base's μ.
    pub mus: Vec<f64>,
    /// What each point scores.
    pub objective: Objective,
    /// How the points' scores make one.
    pub over: Over,
    /// The seed of the optimiser's PRNG and of the noise seeds.
    pub seed: u64,
    /// The units the tuned gains are in.
    pub units: GainUnits,
    /// Generations after generation 0. Usually 24.
    pub generations: usize,
    /// Candidates per generation. Usually 8.
    pub offspring: usize,
}

impl Default for TuneOptions {
    /// φ = 0, 120, 240, 360°, the base's μ, ITAE, worst case, seed 1, rad,
    /// 24 generations of 8.
    fn default() -> Self {
        Self {
            phis_deg: vec![0.0, 120.0, 240.0, 360.0],
            mus: Vec::new(),
            objective: Objective::Itae,
            over: Over::Worst,
            seed: 1,
            units: GainUnits::Radians,
            generations: 24,
            offspring: 8,
        }
    }
}

/// The options as `bowden tune`'s flags and the page's fields give them,
/// as text, read by [`TuneText::options`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TuneText<'a> {
    /// `--phi`: `LO:HI:N` or `LO:HI`, deg.
    pub phi: &'a str,
    /// `--mu`: `LO:HI` or `LO:HI:N`; `None`: the base's μ.
    pub mu: Option<&'a str>,
    /// `--objective`: `itae` or `itae+joule`.
    pub objective: &'a str,
    /// `--over`: `worst` or `mean`.
    pub over: &'a str,
    /// `--seed`: a whole number from 0 to 2³² − 1.
    pub seed: &'a str,
    /// `--units`: `rad` or `deg`.
    pub units: &'a str,
    /// `--generations`.
    pub generations: usize,
}

impl TuneText<'_> {
    /// The options, or the first bad one.
    pub fn options(&self) -> Result<TuneOptions, TuneError> {
        Ok(TuneOptions {
            phis_deg: parse_range("--phi", "phi_deg", self.phi)?,
            mus: match self.mu {
                Some(text) => parse_range("--mu", "mu", text)?,
                None => Vec::new(),
            },
            objective: Objective::parse(self.objective)?,
            over: Over::parse(self.over)?,
            seed: parse_seed(self.seed)?,
            units: parse_units(self.units)?,
            generations: self.generations,
            ..TuneOptions::default()
        })
    }
}
