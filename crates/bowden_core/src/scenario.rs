//! A scenario: every input of a run, typed, validated against [`PARAMS`].

use alloc::string::String;
use core::fmt;

use crate::params::{ParamKind, ParamSpec, PARAMS, V1_DEFAULTS, V2_DEFAULTS};
use crate::text::Shown;

/// The units the control and observer laws see their angles in.
///
/// The laws have fractional powers, so `|x|^α` of an angle in degrees is not
/// `180/π` times the same term in radians: one gain set means two different
/// controllers. See `docs/REPRODUCTION.md`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainUnits {
    /// Angles enter the laws in degrees (and velocities in °/s), and the
    /// law's output is used as it is: the paper's convention.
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

/// Which experiment a run performs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExperimentKind {
    /// A step to `ref_deg` (Table I, Figs. 7–10).
    Step,
    /// Tracking `amp_deg · sin(2π freq_hz t)` (Fig. 11).
    Sine,
    /// The motor's own position loop follows a logarithmic chirp (Fig. 6).
    Sweep,
    /// An identification run: constant-velocity plateaus at three speeds in
    /// both directions within ±`ident_amp_deg`, then a chirp
    /// ([`crate::experiment::Experiment::Ident`]), for `bowden identify`.
    Ident,
}

/// Which plant model a run integrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    /// Motor and secondary pulleys coupled by the cables.
    TwoMass,
    /// The one-mass model (7)–(9).
    Rigid,
    /// The nominal model (10): a double integrator once linearised.
    DoubleIntegrator,
}

/// Which controller computes the torque.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerKind {
    /// The modified twisting law (13)/(18) with feedback linearisation (11).
    Twisting,
    /// PID on the torque.
    Pid,
    /// The Slotine–Li adaptive friction compensator (stand-in for \[9\]).
    Adaptive,
}

/// Where the PID takes its velocity from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PidVelocity {
    /// Backward difference of the measurement.
    Diff,
    /// The selected observer's estimate.
    Observer,
}

/// What the PID's gains are in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PidUnits {
    /// N·m per rad, per rad·s and per rad/s.
    Si,
    /// The LK motor's iqControl counts per degree (per degree·s, per °/s).
    Lk,
}

impl PidUnits {
    /// N·m of output per unit of the PID's output, times the law's units per
    /// rad: the factor that makes the PID's sum a torque from errors in rad.
    pub fn torque_per_si_unit(self, kt_nm_per_a: f64, gear: f64) -> f64 {
        match self {
            Self::Si => 1.0,
            Self::Lk => {
                // LK protocol V2.36, command 0xA1: iqControl ±2048 ↔ ±33 A (MG).
                let amps_per_count = 33.0 / 2048.0;
                180.0 / core::f64::consts::PI * amps_per_count * kt_nm_per_a * gear
            }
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

/// Where the feedback linearisation takes its bending angle from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhiRefSource {
    /// `phi_ref_deg`.
    Given,
    /// The plant's true `phi_deg`.
    True,
}

/// Whether the feedback linearisation (11) knows the arm's load.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadCompensation {
    /// (11) feeds the exact m g ℓ sin θ forward.
    Known,
    /// The load is a disturbance the law does not know.
    None,
}

/// What the super-twisting observer (15) is given as its known input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObserverInput {
    /// The acceleration the nominal model (10) predicts for the applied
    /// torque, in the law's units.
    Model,
    /// The law's own number (τ − feed-forward)/I, unconverted.
    Law,
}

/// Where the gain check takes λ0 from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lambda0Source {
    /// The bound of the disturbance w over the plant's bending range.
    Derived,
    /// The `lambda0` parameter.
    Given,
}

/// Defines [`Scenario`] with one field per row of [`PARAMS`], and the
/// accessors that map keys to fields, from one list. A test checks that the
/// list and the table agree.
macro_rules! scenario_fields {
    (
        numbers { $($n:ident),* $(,)? }
        choices { $($c:ident : $ty:ident { $first:literal => $first_variant:ident $(, $name:literal => $variant:ident)* }),* $(,)? }
    ) => {
        /// Every input of a run. Build one with [`Scenario::default`] and
        /// change it with [`Scenario::set`], which validates against the
        /// parameter table. Each field is documented by its row in [`PARAMS`].
        ///
        /// ```
        /// use bowden_core::Scenario;
        /// let mut s = Scenario::default();
        /// s.set("ref_deg", "30").unwrap();
        /// assert_eq!(s.ref_deg, 30.0);
        /// assert!(s.set("ref_deg", "1e9").is_err());
        /// ```
        #[derive(Clone, Debug, PartialEq)]
        #[allow(missing_docs)]
        pub struct Scenario {
            $(pub $n: f64,)*
            $(pub $c: $ty,)*
        }

        impl Scenario {
            /// A scenario before the table's defaults are applied.
            fn blank() -> Self {
                Self {
                    $($n: 0.0,)*
                    $($c: $ty::$first_variant,)*
                }
            }

            /// The value of a numeric parameter, or `None` for an unknown or
            /// choice key.
            pub fn number(&self, key: &str) -> Option<f64> {
                match key {
                    $(stringify!($n) => Some(self.$n),)*
                    _ => None,
                }
            }

            /// The value of a choice parameter, or `None` for an unknown or
            /// numeric key.
            pub fn choice(&self, key: &str) -> Option<&'static str> {
                match key {
                    $(stringify!($c) => Some(match self.$c {
                        $ty::$first_variant => $first,
                        $($ty::$variant => $name,)*
                    }),)*
                    _ => None,
                }
            }

            pub(crate) fn apply_number(&mut self, key: &str, value: f64) -> bool {
                match key {
                    $(stringify!($n) => self.$n = value,)*
                    _ => return false,
                }
                true
            }

            fn apply_choice(&mut self, key: &str, option: &str) -> bool {
                match (key, option) {
                    $(
                        (stringify!($c), $first) => self.$c = $ty::$first_variant,
                        $((stringify!($c), $name) => self.$c = $ty::$variant,)*
                    )*
                    _ => return false,
                }
                true
            }
        }
    };
}

scenario_fields! {
    numbers { dur_s, ref_deg, amp_deg, freq_hz, sweep_f0_hz, sweep_f1_hz, sweep_amp_deg, ident_amp_deg, ident_vmax_deg_s, phi_deg, mu, f0_n, load_kg, arm_m, rm_m, rs_m, im_kgm2, rotor_kgm2, is_kgm2, k_cable_nm_per_rad, c_cable_nms_per_rad, pretension_n, pre_friction, backlash_deg, coulomb0_nm, visc0_nms_per_rad, visc1_nms_per_rad, stiction_ratio, stribeck_rad_s, phi_ref_deg, mu_ref, l1, l2, alpha, kp, ki, kd, ad_lambda, ad_kd, ad_gamma_i, ad_gamma_c, ad_gamma_v, ad_i0_kgm2, ad_fc0_nm, ad_fv0_nms_per_rad, ad_veps_rad_s, k1, k2, k3, k4, eps, lambda0, h_ms, plant_dt_ms, cpr, noise_counts, jitter_ms, meas_delay, seed, tau_max_nm, kt_nm_per_a, gear }
    choices {
        exp: ExperimentKind { "step" => Step, "sine" => Sine, "sweep" => Sweep, "ident" => Ident },
        model: ModelKind { "two_mass" => TwoMass, "rigid" => Rigid, "double_integrator" => DoubleIntegrator },
        ctrl: ControllerKind { "twisting" => Twisting, "pid" => Pid, "adaptive" => Adaptive },
        pid_vel: PidVelocity { "diff" => Diff, "obs" => Observer },
        pid_units: PidUnits { "si" => Si, "lk" => Lk },
        obs: ObserverKind { "sto_implicit" => StoImplicit, "sto_explicit" => StoExplicit, "diff" => Diff },
        obs_input: ObserverInput { "model" => Model, "law" => Law },
        phi_ref_src: PhiRefSource { "given" => Given, "true" => True },
        load_comp: LoadCompensation { "known" => Known, "none" => None },
        gain_units: GainUnits { "deg" => Degrees, "rad" => Radians },
        lambda0_src: Lambda0Source { "derived" => Derived, "given" => Given },
    }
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
                write!(f, "unknown key `{}`", Shown(key))?;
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
                    Shown(text)
                )?;
                write_allowed(f, spec)
            }
            Self::OutOfRange { spec, value } => {
                write!(f, "`{}`: {value} is out of range; ", spec.key)?;
                write_allowed(f, spec)
            }
            Self::BadChoice { spec, text } => {
                write!(f, "`{}`: `{}` is not an option; ", spec.key, Shown(text))?;
                write_allowed(f, spec)
            }
        }
    }
}

fn write_allowed(f: &mut fmt::Formatter<'_>, spec: &ParamSpec) -> fmt::Result {
    match spec.kind {
        ParamKind::Number {
            min, max, integer, ..
        } => {
            let whole = if integer { "whole numbers " } else { "" };
            write!(f, "allowed: {whole}{min} to {max}")?;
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

impl Default for Scenario {
    /// Every parameter at its default from [`PARAMS`].
    fn default() -> Self {
        let mut s = Scenario::blank();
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
    /// The defaults of link version `version`: [`Scenario::default`] for the
    /// current one, for `"1"` the version-1 defaults of [`V1_DEFAULTS`] and
    /// for `"2"` the version-2 ones of [`V2_DEFAULTS`], so that an older
    /// link keeps its meaning.
    ///
    /// ```
    /// use bowden_core::Scenario;
    /// assert_eq!(Scenario::defaults_of("3"), Scenario::default());
    /// assert_ne!(Scenario::defaults_of("2"), Scenario::default());
    /// ```
    pub fn defaults_of(version: &str) -> Self {
        let mut s = Self::default();
        let table = match version {
            "1" => V1_DEFAULTS,
            "2" => V2_DEFAULTS,
            _ => &[],
        };
        for (key, text) in table {
            let applied = s.set(key, text);
            debug_assert!(
                applied.is_ok(),
                "defaults of v={version}: `{key}={text}`: {applied:?}"
            );
        }
        s
    }

    /// Sets `key` from its text form, validating against the table. On error
    /// nothing changes.
    pub fn set(&mut self, key: &str, text: &str) -> Result<(), ParamError> {
        let Some(spec) = ParamSpec::find(key) else {
            return Err(ParamError::UnknownKey {
                key: key.into(),
                suggestion: suggest(key),
            });
        };
        match spec.kind {
            ParamKind::Number {
                min, max, integer, ..
            } => {
                let value: f64 = text
                    .trim()
                    .parse()
                    .ok()
                    .filter(|v: &f64| v.is_finite())
                    .ok_or_else(|| ParamError::NotANumber {
                        spec,
                        text: text.into(),
                    })?;
                if !(min..=max).contains(&value) || (integer && libm::trunc(value) != value) {
                    return Err(ParamError::OutOfRange { spec, value });
                }
                // −0 and 0 are the same setting; keep links canonical.
                self.apply_number(key, value + 0.0);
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

    /// The value of `key` as text, in the form [`Scenario::set`] reads back
    /// to the same value (numbers in their shortest round-trip form).
    pub fn value_text(&self, key: &str) -> Option<String> {
        if let Some(v) = self.number(key) {
            return Some(alloc::format!("{v}"));
        }
        self.choice(key).map(String::from)
    }

    /// The bending angle the feedback linearisation (11) assumes, deg.
    pub fn assumed_phi_deg(&self) -> f64 {
        match self.phi_ref_src {
            PhiRefSource::Given => self.phi_ref_deg,
            PhiRefSource::True => self.phi_deg,
        }
    }

    /// The control period h in seconds.
    pub fn h_secs(&self) -> f64 {
        self.h_ms * 1e-3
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
    fn every_old_versions_default_is_a_valid_value_of_a_known_key() {
        for table in [V1_DEFAULTS, V2_DEFAULTS] {
            for (key, text) in table {
                assert!(Scenario::default().set(key, text).is_ok(), "{key}={text}");
            }
            let keys: alloc::vec::Vec<&str> = table.iter().map(|(k, _)| *k).collect();
            for (i, k) in keys.iter().enumerate() {
                assert!(!keys[..i].contains(k), "{k} is listed twice");
            }
        }
    }

    #[test]
    fn every_key_whose_default_moved_after_version_2_is_in_the_version_1_table_too() {
        // A v=1 link is read on top of today's defaults and V1_DEFAULTS
        // alone: a key whose default moved since must be in it.
        for (key, _) in V2_DEFAULTS {
            assert!(
                V1_DEFAULTS.iter().any(|(k, _)| k == key),
                "{key} is not in V1_DEFAULTS"
            );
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
