//! The rig's flags, made from the rig table (`bowden_rig::RIG_PARAMS`): one
//! flag a row, `--` and its key with hyphens, its help the row's label and
//! doc with the default and the range the table holds. `bowden drive` takes
//! them all; `bowden rig` the adapter and the motor id. Values are read by
//! `RigOptions::set`, the page's parser too, so a bad one gets the page's
//! message.

use bowden_rig::adapters::ADAPTERS;
use bowden_rig::params::{ADAPTER, MOTOR_ID};
use bowden_rig::{MotorId, RigOptions, RigParamKind, RigParamSpec, RIG_PARAMS};
use std::marker::PhantomData;

use clap::{Arg, ArgAction, ArgMatches, Command};

/// The flag of a table key: `torque_limit_nm` is `torque-limit-nm`.
pub fn flag(key: &str) -> String {
    key.replace('_', "-")
}

/// A row's help: label, unit, doc, when it applies, default and range.
pub fn help(spec: &RigParamSpec) -> String {
    let unit = if spec.unit.is_empty() {
        String::new()
    } else {
        format!(", {}", spec.unit)
    };
    let when = spec
        .matters_when
        .and_then(|(key, value)| {
            let on = RigParamSpec::find(key)?;
            Some(match (on.kind, value) {
                (RigParamKind::Switch, "true") => format!(" Only with --{}.", flag(key)),
                (RigParamKind::Switch, _) => format!(" Not with --{}.", flag(key)),
                _ => format!(" Only with --{} {value}.", flag(key)),
            })
        })
        .unwrap_or_default();
    let range = match spec.kind {
        RigParamKind::Switch => String::new(),
        _ => format!(
            " [default: {}; allowed: {}]",
            spec.default_text(),
            spec.allowed()
        ),
    };
    format!("{}{unit}. {}{when}{range}", spec.label, spec.doc)
}

/// The adapters and their lines, for the help of `--adapter` and
/// `--stop-bits`: `slcan: SLCAN: CANable and friends, 115200 baud 8N1; …`.
pub fn adapters_help() -> String {
    ADAPTERS
        .iter()
        .map(|a| match a.serial {
            Some(serial) => format!("{}: {}, {serial}", a.name, a.label),
            None => format!("{}: {}, USB (not a serial port)", a.name, a.label),
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Which rows of the table a command takes as flags.
pub trait Rows {
    /// The rows, in the table's order.
    fn rows() -> &'static [&'static RigParamSpec];
}

/// Every row but the page's jog (group `jog`): `bowden drive`, which runs
/// experiments, not jogs.
pub struct AllRows;

const fn is_jog(spec: &RigParamSpec) -> bool {
    let (a, b) = (spec.group.as_bytes(), b"jog");
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

const DRIVE_ROWS: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < RIG_PARAMS.len() {
        if !is_jog(&RIG_PARAMS[i]) {
            n += 1;
        }
        i += 1;
    }
    n
};

impl Rows for AllRows {
    fn rows() -> &'static [&'static RigParamSpec] {
        const ALL: [&RigParamSpec; DRIVE_ROWS] = {
            let mut out = [&RIG_PARAMS[0]; DRIVE_ROWS];
            let (mut i, mut n) = (0, 0);
            while i < RIG_PARAMS.len() {
                if !is_jog(&RIG_PARAMS[i]) {
                    out[n] = &RIG_PARAMS[i];
                    n += 1;
                }
                i += 1;
            }
            out
        };
        &ALL
    }
}

/// The adapter and the motor id: `bowden rig`, whose emulated device they
/// describe.
pub struct DeviceRows;

impl Rows for DeviceRows {
    fn rows() -> &'static [&'static RigParamSpec] {
        &[&ADAPTER, &MOTOR_ID]
    }
}

/// Rows of the rig table as flags, as given on the command line: read into
/// [`RigOptions`] by [`TableFlags::options`], which names a bad value.
#[derive(Clone, Debug)]
pub struct TableFlags<R> {
    given: Vec<(&'static str, String)>,
    rows: PhantomData<R>,
}

/// `bowden drive`'s rig flags.
pub type RigFlags = TableFlags<AllRows>;
/// `bowden rig`'s adapter and motor id.
pub type DeviceFlags = TableFlags<DeviceRows>;

impl<R> Default for TableFlags<R> {
    fn default() -> Self {
        Self {
            given: Vec::new(),
            rows: PhantomData,
        }
    }
}

impl<R> TableFlags<R> {
    /// The options the flags give; an error names the setting, the value
    /// and the range.
    pub fn options(&self) -> Result<RigOptions, String> {
        let mut options = RigOptions::default();
        for (key, text) in &self.given {
            options.set(key, text).map_err(|e| e.to_string())?;
        }
        Ok(options)
    }
}

impl DeviceFlags {
    /// The adapter and the motor id; `Err` names the bad value.
    pub fn read(&self) -> Result<(&'static bowden_rig::Adapter, MotorId), String> {
        let options = self.options()?;
        let config = options
            .apply(bowden_rig::RigConfig::default())
            .map_err(|e| e.to_string())?;
        Ok((options.adapter(), config.motor_id))
    }
}

/// The flag of `spec`, for any command.
fn arg(spec: &'static RigParamSpec) -> Arg {
    let mut help = help(spec);
    if spec.id == ADAPTER.id {
        help = format!("{help} ({})", adapters_help());
    }
    let arg = Arg::new(spec.key).long(flag(spec.key)).help(help);
    match spec.kind {
        RigParamKind::Switch => arg.action(ArgAction::SetTrue),
        RigParamKind::Number { .. } => arg.value_name("VALUE").allow_negative_numbers(true),
        RigParamKind::Choice { .. } => arg.value_name("NAME"),
    }
}

impl<R: Rows> clap::FromArgMatches for TableFlags<R> {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        let mut flags = Self::default();
        flags.update_from_arg_matches(matches)?;
        Ok(flags)
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        for spec in R::rows() {
            let text = match spec.kind {
                RigParamKind::Switch => matches.get_flag(spec.key).then(|| "true".to_string()),
                RigParamKind::Number { .. } | RigParamKind::Choice { .. } => {
                    matches.get_one::<String>(spec.key).cloned()
                }
            };
            if let Some(text) = text {
                self.given.retain(|(k, _)| *k != spec.key);
                self.given.push((spec.key, text));
            }
        }
        Ok(())
    }
}

impl<R: Rows> clap::Args for TableFlags<R> {
    fn augment_args(cmd: Command) -> Command {
        R::rows().iter().fold(cmd, |cmd, spec| cmd.arg(arg(spec)))
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}
