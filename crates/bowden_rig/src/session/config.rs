//! How a session is set up: adapter, motor, feedback and safety limits.

use core::fmt;

use bowden_core::math::deg_to_rad;

use crate::adapter::AdapterKind;
use crate::bitrate::Bitrate;
use crate::frame::StandardId;
use crate::lk::{MotorId, MotorModel};
use crate::params::{
    RigParamSpec, ANGLE_LIMIT_DEG, INPUT_TIMEOUT_PAUSE_MS, JOG_SPEED_DEG_S, JOG_STEP_DEG,
    RIG_PARAMS, SECONDARY_ENCODER_CPR, TORQUE_LIMIT_NM, VELOCITY_LIMIT_DEG_S, WATCHDOG_MS,
};
use crate::secondary_encoder::SecondaryEncoderFrame;

/// The longest watchdog a session takes, ms: beyond a second the motor
/// would run on a stale command for too long to call it a watchdog.
pub const MAX_WATCHDOG_MS: f64 = 1000.0;

/// Where the loop's angle measurement comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FeedbackSource {
    /// The motor's own 16-bit rotor encoder, unwrapped and divided by the
    /// gear ratio: θm, which the stiff cables keep close to θs.
    #[default]
    MotorEncoder,
    /// A secondary-encoder node on the bus (see
    /// [`secondary_encoder`](crate::secondary_encoder)): θs itself.
    SecondaryEncoder {
        /// The node's identifier.
        id: StandardId,
        /// Its counts per output turn (AMT102: 8192).
        counts_per_rev: u32,
    },
}

impl FeedbackSource {
    /// A secondary-encoder node on the default identifier 0x300 with
    /// `counts_per_rev` counts per turn.
    pub fn secondary(counts_per_rev: u32) -> Self {
        Self::SecondaryEncoder {
            id: StandardId::new(SecondaryEncoderFrame::DEFAULT_ID).unwrap_or(StandardId::MAX),
            counts_per_rev,
        }
    }
}

/// When in its period the loop reads the angle it commands on (the rig
/// table's [`ANGLE_READ`](crate::params::ANGLE_READ)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AngleRead {
    /// Each period sends state 2 (0x9C) at its start and the torque command
    /// on its reply: the law sees the angle of its own sample, as the
    /// simulation does (`meas_delay=0`). Two frames a period each way. A
    /// reply not back within [`FRESH_WAIT_PERIODS`] of a period is
    /// commanded on the latest angle there is, and counted late.
    #[default]
    Fresh,
    /// One torque command (0xA1) a period, computed from the reply to the
    /// one before: the angle is one period old (`meas_delay=1`).
    Reply,
}

impl AngleRead {
    /// Its name in the rig table and in a recording's CSV.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Fresh => "fresh",
            Self::Reply => "reply",
        }
    }

    /// The read of `name` ([`AngleRead::name`]), if it is one.
    pub fn from_name(name: &str) -> Option<Self> {
        [Self::Fresh, Self::Reply]
            .into_iter()
            .find(|r| r.name() == name)
    }
}

/// How long, in periods, a fresh read waits for its reply before the
/// period is commanded on the latest angle there is.
pub const FRESH_WAIT_PERIODS: f64 = 0.5;

/// The set-up of a [`RigSession`](super::RigSession). The defaults suit the
/// paper's rig: SLCAN at 1 Mbit/s, motor ID 1, the MG4005E-i10, the motor's
/// encoder as feedback; every field a user sets has its default and its
/// range in the rig table ([`RIG_PARAMS`]).
///
/// ```
/// use bowden_rig::RigConfig;
/// let c = RigConfig { torque_limit_nm: 1.0, ..RigConfig::default() };
/// assert!(c.validate().is_ok());
/// assert!(RigConfig { torque_limit_nm: 3.0, ..c }.validate().is_err()); // above the motor's 2.5 N·m
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigConfig {
    /// The adapter's protocol.
    pub adapter: AdapterKind,
    /// The bus bitrate; the LK default is 1 Mbit/s.
    pub bitrate: Bitrate,
    /// The motor's ID (1–32).
    pub motor_id: MotorId,
    /// The motor's constants.
    pub motor: MotorModel,
    /// Where the angle comes from.
    pub feedback: FeedbackSource,
    /// When in its period the angle is read.
    pub angle_read: AngleRead,
    /// Every command is clamped to ±this, N·m at the output, and also to the
    /// scenario's `tau_max_nm`. Must be in (0, `motor.peak_torque_nm`].
    pub torque_limit_nm: f64,
    /// The soft limits on the measured angle, rad, relative to the angle at
    /// arming. Beyond either, the session stops. Usually a little beyond the
    /// experiment's range.
    pub angle_min_rad: f64,
    /// See [`RigConfig::angle_min_rad`].
    pub angle_max_rad: f64,
    /// The session stops when the motor reports an output speed beyond
    /// ±this, rad/s. The MG4005 tops out near 33 rad/s (316 rpm).
    pub velocity_limit_rad_s: f64,
    /// The session stops when a request has gone this long, ms, without a
    /// valid reply (and, with a secondary encoder, without one of its
    /// frames), whatever the control period: 15 ms is three periods at
    /// 200 Hz, 150 at 10 kHz. Checked at every tick, and between ticks by
    /// hosts that call [`RigSession::watch`](super::RigSession::watch) at
    /// [`RigSession::watchdog_deadline`](super::RigSession::watchdog_deadline).
    pub watchdog_ms: f64,
    /// Every this many periods, read state 1 (0x9A) for the error flags.
    pub state1_every: u32,
    /// How many motor-off frames to send before giving up on the echo.
    pub off_attempts: u32,
    /// The pre-flight of arming that proves the motor stops by itself when
    /// its host dies (its input-signal timeout, errorState bit 7).
    pub input_timeout_check: InputTimeoutCheck,
    /// While jogging, the reference ramps to a new target at this speed,
    /// rad/s.
    pub jog_speed_rad_s: f64,
    /// One jog step, rad.
    pub jog_step_rad: f64,
}

/// Whether arming first proves that the motor's own input-signal timeout is
/// on: the only safety that survives the host itself dying (a killed
/// process, a crashed browser, a pulled cable), since nothing then sends
/// motor off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputTimeoutCheck {
    /// Arming clears the flags, holds zero torque for a few periods, sends
    /// nothing for `pause_ms`, and reads state 1: the input-timeout flag
    /// must be set (it is then cleared). `pause_ms` must be longer than the
    /// timeout set in the motor. Without the flag, arming is refused.
    Required {
        /// The pause in commands, ms.
        pause_ms: f64,
    },
    /// Arm without it, at the user's explicit word: a dying host then
    /// leaves the motor on its last command.
    Skipped,
}

impl InputTimeoutCheck {
    /// The default: required, with the rig table's pause
    /// ([`INPUT_TIMEOUT_PAUSE_MS`]: twice the 50 ms timeout docs/HARDWARE.md
    /// asks for).
    pub const DEFAULT: Self = Self::Required {
        pause_ms: INPUT_TIMEOUT_PAUSE_MS.default_number(),
    };
}

impl Default for InputTimeoutCheck {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Default for RigConfig {
    /// The fields no user sets, and every row of [`RIG_PARAMS`] at its
    /// default.
    fn default() -> Self {
        let mut c = Self {
            adapter: AdapterKind::Slcan,
            bitrate: Bitrate::Mbps1,
            motor_id: MotorId::default(),
            motor: MotorModel::MG4005E_I10,
            feedback: FeedbackSource::MotorEncoder,
            angle_read: AngleRead::Fresh,
            torque_limit_nm: 0.0,
            angle_min_rad: 0.0,
            angle_max_rad: 0.0,
            velocity_limit_rad_s: 0.0,
            watchdog_ms: 0.0,
            state1_every: 20,
            off_attempts: 3,
            input_timeout_check: InputTimeoutCheck::DEFAULT,
            jog_speed_rad_s: 0.0,
            jog_step_rad: 0.0,
        };
        for spec in RIG_PARAMS {
            super::options::apply_value(&mut c, spec, spec.default_value());
        }
        c
    }
}

impl RigConfig {
    /// Checks every field, the ones a user sets against the rig table's
    /// ranges; the first problem found is returned.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let m = &self.motor;
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !(positive(m.gear_ratio)
            && positive(m.kt_nm_per_a)
            && positive(m.iq_amps_per_lsb)
            && positive(m.peak_torque_nm)
            && (1..=16).contains(&m.encoder_bits))
        {
            return Err(ConfigError::MotorModel);
        }
        in_range(&TORQUE_LIMIT_NM, self.torque_limit_nm, 1.0)?;
        if self.torque_limit_nm > m.peak_torque_nm {
            return Err(ConfigError::TorqueLimit {
                value_nm: self.torque_limit_nm,
                peak_nm: m.peak_torque_nm,
            });
        }
        if !(self.angle_min_rad < 0.0 && self.angle_max_rad > 0.0) {
            return Err(ConfigError::AngleLimits {
                min_rad: self.angle_min_rad,
                max_rad: self.angle_max_rad,
            });
        }
        // Compared in radians with the range in radians: the same product
        // as the conversion of a value in degrees, so an edge stays in.
        let rad = deg_to_rad(1.0);
        in_range(&ANGLE_LIMIT_DEG, -self.angle_min_rad, rad)?;
        in_range(&ANGLE_LIMIT_DEG, self.angle_max_rad, rad)?;
        in_range(&VELOCITY_LIMIT_DEG_S, self.velocity_limit_rad_s, rad)?;
        in_range(&WATCHDOG_MS, self.watchdog_ms, 1.0)?;
        in_range(&JOG_SPEED_DEG_S, self.jog_speed_rad_s, rad)?;
        in_range(&JOG_STEP_DEG, self.jog_step_rad, rad)?;
        if let InputTimeoutCheck::Required { pause_ms } = self.input_timeout_check {
            in_range(&INPUT_TIMEOUT_PAUSE_MS, pause_ms, 1.0)?;
        }
        for (name, n) in [
            ("state1_every", self.state1_every),
            ("off_attempts", self.off_attempts),
        ] {
            if n == 0 {
                return Err(ConfigError::ZeroCount(name));
            }
        }
        if let FeedbackSource::SecondaryEncoder { counts_per_rev, .. } = self.feedback {
            in_range(&SECONDARY_ENCODER_CPR, f64::from(counts_per_rev), 1.0)?;
        }
        if self.adapter == AdapterKind::Slcan && self.bitrate.slcan_code().is_none() {
            return Err(ConfigError::SlcanBitrate(self.bitrate));
        }
        Ok(())
    }
}

/// `value` (the row's unit times `scale`) within the row's range, or the
/// error that names the key, the value in the row's unit and the range.
fn in_range(spec: &'static RigParamSpec, value: f64, scale: f64) -> Result<(), ConfigError> {
    if spec.allows_scaled(value, scale) {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            spec,
            value: value / scale,
        })
    }
}

/// Why a session could not be set up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConfigError {
    /// A motor constant is not positive and finite, or the encoder is not
    /// 1–16 bits.
    MotorModel,
    /// A setting of the rig table is outside its range.
    OutOfRange {
        /// Its row.
        spec: &'static RigParamSpec,
        /// The value, in the row's unit.
        value: f64,
    },
    /// The torque limit is above this motor model's peak.
    TorqueLimit {
        /// The limit given, N·m.
        value_nm: f64,
        /// The motor's peak, N·m.
        peak_nm: f64,
    },
    /// The angle limits do not bracket the start (min < 0 < max).
    AngleLimits {
        /// The lower limit given, rad.
        min_rad: f64,
        /// The upper limit given, rad.
        max_rad: f64,
    },
    /// A count that must be at least 1 is 0.
    ZeroCount(&'static str),
    /// SLCAN has no `Sn` code for this bitrate.
    SlcanBitrate(Bitrate),
    /// The rig drives torque; the sweep needs the motor's own position loop.
    SweepNotSupported,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::MotorModel => f.write_str(
                "the motor model needs a positive gear ratio, Kt, iq scale and peak torque, and a 1–16 bit encoder",
            ),
            Self::OutOfRange { spec, value } => write!(
                f,
                "`{}`: {value} is out of range; allowed: {}",
                spec.key,
                spec.allowed()
            ),
            Self::TorqueLimit { value_nm, peak_nm } => write!(
                f,
                "torque limit {value_nm} N·m is above the motor's peak of {peak_nm} N·m"
            ),
            Self::AngleLimits { min_rad, max_rad } => write!(
                f,
                "angle limits [{min_rad}, {max_rad}] rad must satisfy min < 0 < max"
            ),
            Self::ZeroCount(name) => write!(f, "`{name}` must be at least 1"),
            Self::SlcanBitrate(b) => write!(f, "SLCAN cannot select {b}"),
            Self::SweepNotSupported => f.write_str(
                "the sweep runs on the motor's position loop; the rig session drives torque (step or sine)",
            ),
        }
    }
}
