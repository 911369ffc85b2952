//! The rig's settings table: the single source of truth for what a user
//! sets on a rig session, as [`bowden_core::PARAMS`] is for the simulator.
//!
//! Each row carries its key, unit, default, range and doc. From
//! [`RIG_PARAMS`] come [`RigConfig::default`](crate::RigConfig), the
//! validation of [`RigOptions::set`](crate::RigOptions::set) and
//! [`RigConfig::validate`](crate::RigConfig::validate), `bowden drive`'s
//! flags and their help, and the page's rig controls (through wasm). Nothing
//! else restates a default or a range.
//!
//! ```
//! use bowden_rig::params::{RigParamKind, RIG_PARAMS, TORQUE_LIMIT_NM};
//! assert_eq!(TORQUE_LIMIT_NM.key, "torque_limit_nm");
//! assert_eq!(TORQUE_LIMIT_NM.default_number(), 2.5);
//! assert!(RIG_PARAMS.iter().any(|p| matches!(p.kind, RigParamKind::Switch)));
//! ```

use core::fmt;

use crate::adapters::ADAPTERS;
use crate::lk::{MotorId, MotorModel};
use crate::session::MAX_WATCHDOG_MS;

/// Which setting a row is, so that code applying a setting matches on it
/// exhaustively: a row added without its effect does not compile.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RigParam {
    /// See [`ADAPTER`].
    Adapter,
    /// See [`MOTOR_ID`].
    MotorId,
    /// See [`TORQUE_LIMIT_NM`].
    TorqueLimitNm,
    /// See [`ANGLE_LIMIT_DEG`].
    AngleLimitDeg,
    /// See [`VELOCITY_LIMIT_DEG_S`].
    VelocityLimitDegS,
    /// See [`WATCHDOG_MS`].
    WatchdogMs,
    /// See [`FEEDBACK`].
    Feedback,
    /// See [`ANGLE_READ`].
    AngleRead,
    /// See [`SECONDARY_ENCODER_ID`].
    SecondaryEncoderId,
    /// See [`SECONDARY_ENCODER_CPR`].
    SecondaryEncoderCpr,
    /// See [`SKIP_INPUT_TIMEOUT_CHECK`].
    SkipInputTimeoutCheck,
    /// See [`INPUT_TIMEOUT_PAUSE_MS`].
    InputTimeoutPauseMs,
    /// See [`JOG_SPEED_DEG_S`].
    JogSpeedDegS,
    /// See [`JOG_STEP_DEG`].
    JogStepDeg,
}

/// One option of a choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ChoiceOption {
    /// The name a value is given by.
    pub name: &'static str,
    /// A human label.
    pub label: &'static str,
}

/// What values a setting takes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "type", rename_all = "snake_case"))]
pub enum RigParamKind {
    /// A real number in `[min, max]`.
    Number {
        /// The default value.
        default: f64,
        /// The smallest allowed value.
        min: f64,
        /// The largest allowed value.
        max: f64,
        /// A sensible input step for the page.
        step: f64,
        /// Whole numbers only (ids, counts); they may be given in 0x-hex.
        integer: bool,
    },
    /// One of a list of names.
    Choice {
        /// The options, in display order.
        options: &'static [ChoiceOption],
        /// The default's name.
        default: &'static str,
    },
    /// Off unless given (`true` or `false`): a CLI switch, a checkbox.
    Switch,
}

/// One row of the rig table.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RigParamSpec {
    /// Which setting, for code.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub id: RigParam,
    /// The key: `bowden drive --torque-limit-nm` is the key with hyphens,
    /// and the page's options object uses it as it is.
    pub key: &'static str,
    /// A human label.
    pub label: &'static str,
    /// The unit as shown to people, or `""`.
    pub unit: &'static str,
    /// The group the page shows it in: `connection`, `limits`, `feedback`,
    /// `preflight` or `jog`. The `jog` rows set the page's jog
    /// ([`RigSession::start_jog`](crate::RigSession::start_jog)); `bowden
    /// drive` runs experiments, not jogs, and has no flags for them.
    pub group: &'static str,
    /// Allowed values and the default.
    pub kind: RigParamKind,
    /// What it is and what it does; no default or range (those come from
    /// `kind`).
    pub doc: &'static str,
    /// It has an effect only when the setting `.0` is `.1` (a choice's name,
    /// or `true`/`false` for a switch); given otherwise, it is refused.
    pub matters_when: Option<(&'static str, &'static str)>,
}

impl RigParamSpec {
    /// The row for `key`, if there is one.
    pub fn find(key: &str) -> Option<&'static RigParamSpec> {
        RIG_PARAMS.iter().find(|p| p.key == key)
    }

    /// The row of `id`.
    pub fn of(id: RigParam) -> &'static RigParamSpec {
        RIG_PARAMS.iter().find(|p| p.id == id).unwrap_or(&ADAPTER)
    }

    /// The default of a number row (0 for other kinds).
    pub const fn default_number(&self) -> f64 {
        match self.kind {
            RigParamKind::Number { default, .. } => default,
            RigParamKind::Choice { .. } | RigParamKind::Switch => 0.0,
        }
    }

    /// The default as text, in the form [`RigOptions::set`](crate::RigOptions::set)
    /// reads: `2.5`, `slcan`, `false`.
    pub fn default_text(&self) -> alloc::string::String {
        match self.kind {
            RigParamKind::Number { default, .. } => alloc::format!("{default}"),
            RigParamKind::Choice { default, .. } => default.into(),
            RigParamKind::Switch => "false".into(),
        }
    }

    /// Whether `value`, in this row's unit, is allowed. Not a number row:
    /// false.
    pub fn allows(&self, value: f64) -> bool {
        self.allows_scaled(value, 1.0)
    }

    /// Whether `value`, in this row's unit times `scale` (an SI value, say),
    /// is within the range times `scale`, and whole where it must be.
    pub fn allows_scaled(&self, value: f64, scale: f64) -> bool {
        match self.kind {
            RigParamKind::Number {
                min, max, integer, ..
            } => {
                (min * scale..=max * scale).contains(&value)
                    && (!integer || libm::trunc(value) == value)
            }
            RigParamKind::Choice { .. } | RigParamKind::Switch => false,
        }
    }

    /// What is allowed, as the errors and the CLI help say it:
    /// `0.01 to 2.5 N·m`, `whole numbers 1 to 32`, `slcan, usbcana`,
    /// `true or false`.
    pub fn allowed(&self) -> Allowed<'_> {
        Allowed(self)
    }
}

/// See [`RigParamSpec::allowed`].
pub struct Allowed<'a>(&'a RigParamSpec);

impl fmt::Display for Allowed<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let spec = self.0;
        match spec.kind {
            RigParamKind::Number {
                min, max, integer, ..
            } => {
                let whole = if integer { "whole numbers " } else { "" };
                write!(f, "{whole}{min} to {max}")?;
                if !spec.unit.is_empty() {
                    write!(f, " {}", spec.unit)?;
                }
                Ok(())
            }
            RigParamKind::Choice { options, .. } => {
                for (i, o) in options.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    f.write_str(o.name)?;
                }
                Ok(())
            }
            RigParamKind::Switch => f.write_str("true or false"),
        }
    }
}

const fn number(default: f64, min: f64, max: f64, step: f64) -> RigParamKind {
    RigParamKind::Number {
        default,
        min,
        max,
        step,
        integer: false,
    }
}

const fn integer(default: f64, min: f64, max: f64) -> RigParamKind {
    RigParamKind::Number {
        default,
        min,
        max,
        step: 1.0,
        integer: true,
    }
}

/// The adapter choice, one option per [`ADAPTERS`] entry.
const ADAPTER_OPTIONS: [ChoiceOption; ADAPTERS.len()] = {
    let mut out = [ChoiceOption {
        name: "",
        label: "",
    }; ADAPTERS.len()];
    let mut i = 0;
    while i < ADAPTERS.len() {
        out[i] = ChoiceOption {
            name: ADAPTERS[i].name,
            label: ADAPTERS[i].label,
        };
        i += 1;
    }
    out
};

/// The adapter on the serial port: its protocol and line settings.
pub const ADAPTER: RigParamSpec = RigParamSpec {
    id: RigParam::Adapter,
    key: "adapter",
    label: "Adapter",
    unit: "",
    group: "connection",
    kind: RigParamKind::Choice {
        options: &ADAPTER_OPTIONS,
        default: ADAPTERS[0].name,
    },
    doc: "The USB-CAN adapter on the serial port; it fixes the protocol and the serial line settings.",
    matters_when: None,
};

/// The motor's id on the bus.
pub const MOTOR_ID: RigParamSpec = RigParamSpec {
    id: RigParam::MotorId,
    key: "motor_id",
    label: "Motor id",
    unit: "",
    group: "connection",
    kind: integer(1.0, 1.0, MotorId::MAX as f64),
    doc: "The LK motor's id (its DIP switch or LK-Motor Tool): commands go to 0x140 + id; replies on 0x140 + id or 0x180 + id are both accepted.",
    matters_when: None,
};

/// The torque limit.
pub const TORQUE_LIMIT_NM: RigParamSpec = RigParamSpec {
    id: RigParam::TorqueLimitNm,
    key: "torque_limit_nm",
    label: "Torque limit",
    unit: "N·m",
    group: "limits",
    kind: number(
        MotorModel::MG4005E_I10.peak_torque_nm,
        0.01,
        MotorModel::MG4005E_I10.peak_torque_nm,
        0.01,
    ),
    doc: "Every command is clamped to ± this at the output, and to the scenario's tau_max_nm; at most the MG4005's peak torque.",
    matters_when: None,
};

/// The soft angle limits.
pub const ANGLE_LIMIT_DEG: RigParamSpec = RigParamSpec {
    id: RigParam::AngleLimitDeg,
    key: "angle_limit_deg",
    label: "Soft angle limit",
    unit: "deg",
    group: "limits",
    kind: number(180.0, 1.0, 3600.0, 1.0),
    doc: "± from the angle at arming, on the measured angle and the motor's: beyond it the run stops with motor off. A step beyond it stops at the limit.",
    matters_when: None,
};

/// The velocity limit.
pub const VELOCITY_LIMIT_DEG_S: RigParamSpec = RigParamSpec {
    id: RigParam::VelocityLimitDegS,
    key: "velocity_limit_deg_s",
    label: "Velocity limit",
    unit: "deg/s",
    group: "limits",
    kind: number(1146.0, 1.0, 20000.0, 10.0),
    doc: "At the output: a reply faster than this stops the run with motor off. The MG4005 tops out near 1900 deg/s (316 rpm).",
    matters_when: None,
};

/// The watchdog.
pub const WATCHDOG_MS: RigParamSpec = RigParamSpec {
    id: RigParam::WatchdogMs,
    key: "watchdog_ms",
    label: "Watchdog",
    unit: "ms",
    group: "limits",
    kind: number(15.0, 1.0, MAX_WATCHDOG_MS, 1.0),
    doc: "A request unanswered this long stops the run with motor off, whatever the control period h_ms.",
    matters_when: None,
};

/// Where the loop's angle comes from.
pub const FEEDBACK: RigParamSpec = RigParamSpec {
    id: RigParam::Feedback,
    key: "feedback",
    label: "Angle from",
    unit: "",
    group: "feedback",
    kind: RigParamKind::Choice {
        options: &[
            ChoiceOption {
                name: "motor",
                label: "the motor's encoder ÷ gear",
            },
            ChoiceOption {
                name: "secondary",
                label: "a secondary-encoder node",
            },
        ],
        default: "motor",
    },
    doc: "The angle the loop closes on: the motor's own encoder divided by the gear ratio (θm), or a secondary-encoder node on the bus (θs itself; its frame is in docs/HARDWARE.md).",
    matters_when: None,
};

/// When in its period the loop reads the angle it commands on.
pub const ANGLE_READ: RigParamSpec = RigParamSpec {
    id: RigParam::AngleRead,
    key: "angle_read",
    label: "Angle read",
    unit: "",
    group: "feedback",
    kind: RigParamKind::Choice {
        options: &[
            ChoiceOption {
                name: "fresh",
                label: "a fresh read each period",
            },
            ChoiceOption {
                name: "reply",
                label: "the last command's reply",
            },
        ],
        default: "fresh",
    },
    doc: "fresh: each period reads state 2 (0x9C) and commands on its reply, so the law sees the angle of its own sample, as the simulation does; a reply not back within half a period is commanded on the latest angle and counted late. reply: one torque command a period, on the angle its predecessor's reply carried, one period old (the simulation's meas_delay=1).",
    matters_when: None,
};

/// The secondary-encoder node's id.
pub const SECONDARY_ENCODER_ID: RigParamSpec = RigParamSpec {
    id: RigParam::SecondaryEncoderId,
    key: "secondary_encoder_id",
    label: "Secondary encoder CAN id",
    unit: "",
    group: "feedback",
    kind: integer(
        crate::secondary_encoder::SecondaryEncoderFrame::DEFAULT_ID as f64,
        0.0,
        crate::frame::StandardId::MAX.as_raw() as f64,
    ),
    doc: "The standard CAN id the secondary-encoder node sends on (0x-hex allowed).",
    matters_when: Some(("feedback", "secondary")),
};

/// The secondary encoder's resolution.
pub const SECONDARY_ENCODER_CPR: RigParamSpec = RigParamSpec {
    id: RigParam::SecondaryEncoderCpr,
    key: "secondary_encoder_cpr",
    label: "Secondary encoder counts per turn",
    unit: "",
    group: "feedback",
    kind: integer(8192.0, 1.0, 16_777_216.0),
    doc: "The secondary encoder's counts per output turn (an AMT102 gives 8192).",
    matters_when: Some(("feedback", "secondary")),
};

/// Arming without the input-timeout pre-flight.
pub const SKIP_INPUT_TIMEOUT_CHECK: RigParamSpec = RigParamSpec {
    id: RigParam::SkipInputTimeoutCheck,
    key: "skip_input_timeout_check",
    label: "Arm without proving the motor's input-signal timeout",
    unit: "",
    group: "preflight",
    kind: RigParamKind::Switch,
    doc: "Unsafe: if the host dies mid-run (a killed process, a closed page, a pulled cable), the motor keeps its last torque. Arming otherwise first proves the motor's own input-signal timeout (errorState bit 7).",
    matters_when: None,
};

/// The pre-flight's pause.
pub const INPUT_TIMEOUT_PAUSE_MS: RigParamSpec = RigParamSpec {
    id: RigParam::InputTimeoutPauseMs,
    key: "input_timeout_pause_ms",
    label: "Pre-flight pause",
    unit: "ms",
    group: "preflight",
    kind: number(100.0, 1.0, MAX_WATCHDOG_MS, 1.0),
    doc: "How long arming's pre-flight sends nothing, after three periods of zero torque, before it reads the input-timeout flag: longer than the timeout set in the motor.",
    matters_when: Some(("skip_input_timeout_check", "false")),
};

/// How fast the jog's reference moves to a new target.
pub const JOG_SPEED_DEG_S: RigParamSpec = RigParamSpec {
    id: RigParam::JogSpeedDegS,
    key: "jog_speed_deg_s",
    label: "Jog speed",
    unit: "deg/s",
    group: "jog",
    kind: number(60.0, 1.0, 720.0, 1.0),
    doc: "While jogging, the reference moves to a new target at this speed (a ramp, not a step), so a long move does not hit the torque limit at once.",
    matters_when: None,
};

/// How far one jog button moves the target.
pub const JOG_STEP_DEG: RigParamSpec = RigParamSpec {
    id: RigParam::JogStepDeg,
    key: "jog_step_deg",
    label: "Jog step",
    unit: "deg",
    group: "jog",
    kind: number(10.0, 0.1, 90.0, 0.1),
    doc: "How far each jog button (and each arrow key on the jog slider) moves the target.",
    matters_when: None,
};

/// Every rig setting, in the order they apply (a choice before the rows
/// that matter only for one of its options).
pub const RIG_PARAMS: &[RigParamSpec] = &[
    ADAPTER,
    MOTOR_ID,
    TORQUE_LIMIT_NM,
    ANGLE_LIMIT_DEG,
    VELOCITY_LIMIT_DEG_S,
    WATCHDOG_MS,
    FEEDBACK,
    ANGLE_READ,
    SECONDARY_ENCODER_ID,
    SECONDARY_ENCODER_CPR,
    SKIP_INPUT_TIMEOUT_CHECK,
    INPUT_TIMEOUT_PAUSE_MS,
    JOG_SPEED_DEG_S,
    JOG_STEP_DEG,
];
