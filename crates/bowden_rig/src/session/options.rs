//! The settings a user gives, by the rig table's keys: what `bowden drive`'s
//! flags and the page's rig controls hand over. One parser and one
//! conversion to a [`RigConfig`] for both.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;

use bowden_core::math::deg_to_rad;

use super::config::{AngleRead, ConfigError, FeedbackSource, InputTimeoutCheck, RigConfig};
use crate::adapters::Adapter;
use crate::frame::StandardId;
use crate::lk::MotorId;
use crate::params::{
    RigParam, RigParamKind, RigParamSpec, INPUT_TIMEOUT_PAUSE_MS, RIG_PARAMS,
    SECONDARY_ENCODER_CPR, SECONDARY_ENCODER_ID,
};

/// A setting's value, parsed and checked against its row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RigValue {
    /// A number row's value, in the row's unit.
    Number(f64),
    /// A choice row's option name.
    Choice(&'static str),
    /// A switch row's state.
    Switch(bool),
}

impl RigValue {
    fn number(self) -> Option<f64> {
        match self {
            Self::Number(v) => Some(v),
            Self::Choice(_) | Self::Switch(_) => None,
        }
    }

    /// The value as the table's `matters_when` names it.
    fn text(self) -> Option<&'static str> {
        match self {
            Self::Number(_) => None,
            Self::Choice(name) => Some(name),
            Self::Switch(on) => Some(if on { "true" } else { "false" }),
        }
    }
}

impl RigParamSpec {
    /// The row's default as a value.
    pub fn default_value(&self) -> RigValue {
        match self.kind {
            RigParamKind::Number { default, .. } => RigValue::Number(default),
            RigParamKind::Choice { default, .. } => RigValue::Choice(default),
            RigParamKind::Switch => RigValue::Switch(false),
        }
    }

    /// Reads `text` as this row's value: a number in range (whole numbers
    /// also in 0x-hex), an option's name, or `true`/`false`.
    pub fn parse(&'static self, text: &str) -> Result<RigValue, RigParamError> {
        let text = text.trim();
        match self.kind {
            RigParamKind::Number { integer, .. } => {
                let hex = text
                    .strip_prefix("0x")
                    .or_else(|| text.strip_prefix("0X"))
                    .filter(|_| integer);
                let value = match hex {
                    Some(digits) => u32::from_str_radix(digits, 16).ok().map(f64::from),
                    None => text.parse::<f64>().ok().filter(|v| v.is_finite()),
                }
                .ok_or_else(|| RigParamError::NotANumber {
                    spec: self,
                    text: text.into(),
                })?;
                if !self.allows(value) {
                    return Err(RigParamError::OutOfRange { spec: self, value });
                }
                // −0 and 0 are the same setting.
                Ok(RigValue::Number(value + 0.0))
            }
            RigParamKind::Choice { options, .. } => options
                .iter()
                .find(|o| o.name == text)
                .map(|o| RigValue::Choice(o.name))
                .ok_or_else(|| RigParamError::BadChoice {
                    spec: self,
                    text: text.into(),
                }),
            RigParamKind::Switch => match text {
                "true" => Ok(RigValue::Switch(true)),
                "false" => Ok(RigValue::Switch(false)),
                _ => Err(RigParamError::NotASwitch {
                    spec: self,
                    text: text.into(),
                }),
            },
        }
    }
}

/// Why a setting could not be read. The message names the key, the value
/// and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum RigParamError {
    /// No row has this key.
    UnknownKey(String),
    /// The text is not a finite number.
    NotANumber {
        /// The row.
        spec: &'static RigParamSpec,
        /// The text as given.
        text: String,
    },
    /// The number is outside the row's range.
    OutOfRange {
        /// The row.
        spec: &'static RigParamSpec,
        /// The value as given.
        value: f64,
    },
    /// The name is not one of the options.
    BadChoice {
        /// The row.
        spec: &'static RigParamSpec,
        /// The text as given.
        text: String,
    },
    /// A switch given something other than `true` or `false`.
    NotASwitch {
        /// The row.
        spec: &'static RigParamSpec,
        /// The text as given.
        text: String,
    },
}

impl fmt::Display for RigParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownKey(key) => {
                write!(f, "unknown rig setting `{}`; allowed: ", key.escape_debug())?;
                for (i, spec) in RIG_PARAMS.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    f.write_str(spec.key)?;
                }
                Ok(())
            }
            Self::NotANumber { spec, text } => write!(
                f,
                "`{}`: `{}` is not a finite number; allowed: {}",
                spec.key,
                text.escape_debug(),
                spec.allowed()
            ),
            Self::OutOfRange { spec, value } => write!(
                f,
                "`{}`: {value} is out of range; allowed: {}",
                spec.key,
                spec.allowed()
            ),
            Self::BadChoice { spec, text } | Self::NotASwitch { spec, text } => write!(
                f,
                "`{}`: `{}` is not an option; allowed: {}",
                spec.key,
                text.escape_debug(),
                spec.allowed()
            ),
        }
    }
}

/// Why options could not become a configuration: one line naming the
/// setting and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum OptionsError {
    /// A setting was given where it has no effect (a pause with the check
    /// skipped, a secondary-encoder id with the motor's encoder as feedback).
    DoesNotMatter {
        /// The setting given.
        spec: &'static RigParamSpec,
        /// The setting it depends on.
        on: &'static RigParamSpec,
        /// The value `on` must have.
        value: &'static str,
    },
    /// The configuration they make is invalid.
    Config(ConfigError),
}

impl fmt::Display for OptionsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::DoesNotMatter { spec, on, value } => write!(
                f,
                "`{}` was given, but it applies only when `{}` is {value}; allowed: one or the other",
                spec.key, on.key
            ),
            Self::Config(e) => write!(f, "{e}"),
        }
    }
}

/// Settings on top of a base [`RigConfig`], each read and checked against
/// its row of [`RIG_PARAMS`] as it is set.
///
/// ```
/// use bowden_rig::{RigConfig, RigOptions};
/// let mut o = RigOptions::default();
/// o.set("torque_limit_nm", "0.5").unwrap();
/// o.set("adapter", "usbcana").unwrap();
/// let c = o.apply(RigConfig::default()).unwrap();
/// assert_eq!(c.torque_limit_nm, 0.5);
/// let e = o.set("watchdog_ms", "0").unwrap_err();
/// assert_eq!(e.to_string(), "`watchdog_ms`: 0 is out of range; allowed: 1 to 1000 ms");
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RigOptions {
    given: Vec<(&'static RigParamSpec, RigValue)>,
}

impl RigOptions {
    /// Sets `key` from its text; on error nothing changes.
    pub fn set(&mut self, key: &str, text: &str) -> Result<(), RigParamError> {
        let spec = RigParamSpec::find(key).ok_or_else(|| RigParamError::UnknownKey(key.into()))?;
        let value = spec.parse(text)?;
        self.given.retain(|(s, _)| s.id != spec.id);
        self.given.push((spec, value));
        Ok(())
    }

    /// The value given for `id`, if any.
    pub fn get(&self, id: RigParam) -> Option<RigValue> {
        self.given.iter().find(|(s, _)| s.id == id).map(|(_, v)| *v)
    }

    /// The adapter given, or the table's default: whose serial settings the
    /// host opens its port with.
    pub fn adapter(&self) -> &'static Adapter {
        let name = match self.get(RigParam::Adapter) {
            Some(RigValue::Choice(name)) => name,
            _ => match crate::params::ADAPTER.kind {
                RigParamKind::Choice { default, .. } => default,
                RigParamKind::Number { .. } | RigParamKind::Switch => "",
            },
        };
        Adapter::find(name).unwrap_or(&crate::adapters::ADAPTERS[0])
    }

    /// `base` with these settings applied, in the table's order, validated.
    pub fn apply(&self, base: RigConfig) -> Result<RigConfig, OptionsError> {
        for (spec, _) in &self.given {
            let Some((key, value)) = spec.matters_when else {
                continue;
            };
            let Some(on) = RigParamSpec::find(key) else {
                continue;
            };
            let now = self.get(on.id).unwrap_or_else(|| on.default_value());
            if now.text() != Some(value) {
                return Err(OptionsError::DoesNotMatter { spec, on, value });
            }
        }
        let mut c = base;
        for spec in RIG_PARAMS {
            if let Some(value) = self.get(spec.id) {
                apply_value(&mut c, spec, value);
            }
        }
        c.validate().map_err(OptionsError::Config)?;
        Ok(c)
    }
}

/// Puts a setting's value into `c`: the one place that knows which fields
/// a row sets. Values come from [`RigParamSpec::parse`] or the table's
/// defaults, so they are in range; one of the wrong kind changes nothing.
pub(super) fn apply_value(c: &mut RigConfig, spec: &RigParamSpec, value: RigValue) {
    let number = value.number();
    match spec.id {
        RigParam::Adapter => {
            if let Some(adapter) = value.text().and_then(Adapter::find) {
                c.adapter = adapter.protocol;
            }
        }
        RigParam::MotorId => {
            if let Some(id) = number.and_then(|v| MotorId::new(v as u8)) {
                c.motor_id = id;
            }
        }
        RigParam::TorqueLimitNm => {
            if let Some(v) = number {
                c.torque_limit_nm = v;
            }
        }
        RigParam::AngleLimitDeg => {
            if let Some(v) = number {
                c.angle_min_rad = -deg_to_rad(v);
                c.angle_max_rad = deg_to_rad(v);
            }
        }
        RigParam::VelocityLimitDegS => {
            if let Some(v) = number {
                c.velocity_limit_rad_s = deg_to_rad(v);
            }
        }
        RigParam::WatchdogMs => {
            if let Some(v) = number {
                c.watchdog_ms = v;
            }
        }
        RigParam::Feedback => match value.text() {
            // A secondary encoder already set up keeps its id and counts.
            Some("secondary") if c.feedback == FeedbackSource::MotorEncoder => {
                c.feedback = FeedbackSource::SecondaryEncoder {
                    id: StandardId::new(SECONDARY_ENCODER_ID.default_number() as u16)
                        .unwrap_or(StandardId::MAX),
                    counts_per_rev: SECONDARY_ENCODER_CPR.default_number() as u32,
                };
            }
            Some("secondary") | None => {}
            Some(_) => c.feedback = FeedbackSource::MotorEncoder,
        },
        RigParam::AngleRead => match value.text() {
            Some("reply") => c.angle_read = AngleRead::Reply,
            Some("fresh") => c.angle_read = AngleRead::Fresh,
            _ => {}
        },
        RigParam::SecondaryEncoderId => {
            let raw = number.and_then(|v| StandardId::new(v as u16));
            if let (FeedbackSource::SecondaryEncoder { id, .. }, Some(raw)) = (&mut c.feedback, raw)
            {
                *id = raw;
            }
        }
        RigParam::SecondaryEncoderCpr => {
            if let (FeedbackSource::SecondaryEncoder { counts_per_rev, .. }, Some(v)) =
                (&mut c.feedback, number)
            {
                *counts_per_rev = v as u32;
            }
        }
        RigParam::SkipInputTimeoutCheck => match value {
            RigValue::Switch(true) => c.input_timeout_check = InputTimeoutCheck::Skipped,
            RigValue::Switch(false) if c.input_timeout_check == InputTimeoutCheck::Skipped => {
                c.input_timeout_check = InputTimeoutCheck::Required {
                    pause_ms: INPUT_TIMEOUT_PAUSE_MS.default_number(),
                };
            }
            _ => {}
        },
        RigParam::InputTimeoutPauseMs => {
            if let Some(pause_ms) = number {
                c.input_timeout_check = InputTimeoutCheck::Required { pause_ms };
            }
        }
        RigParam::JogSpeedDegS => {
            if let Some(v) = number {
                c.jog_speed_rad_s = deg_to_rad(v);
            }
        }
        RigParam::JogStepDeg => {
            if let Some(v) = number {
                c.jog_step_rad = deg_to_rad(v);
            }
        }
    }
}
