//! The payloads of the motor's replies.

use core::fmt;

/// The errorState byte of the 0x9A / 0x9B replies (V2.36 §1, its table).
/// Older firmware sets only bits 0 and 3.
///
/// ```
/// use bowden_rig::lk::ErrorFlags;
/// let flags = ErrorFlags(0b1000_0001);
/// assert!(flags.contains(ErrorFlags::LOW_VOLTAGE));
/// assert_eq!(flags.to_string(), "low voltage, input-signal timeout");
/// assert_eq!(ErrorFlags::NONE.to_string(), "none");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ErrorFlags(pub u8);

impl ErrorFlags {
    /// No flag set.
    pub const NONE: Self = Self(0);
    /// Bit 0: low-voltage protection (低压保护).
    pub const LOW_VOLTAGE: Self = Self(1 << 0);
    /// Bit 1: high-voltage protection (高压保护).
    pub const HIGH_VOLTAGE: Self = Self(1 << 1);
    /// Bit 2: driver over-temperature (驱动过温).
    pub const DRIVER_OVER_TEMPERATURE: Self = Self(1 << 2);
    /// Bit 3: motor over-temperature (电机过温).
    pub const MOTOR_OVER_TEMPERATURE: Self = Self(1 << 3);
    /// Bit 4: motor over-current (电机过流).
    pub const OVER_CURRENT: Self = Self(1 << 4);
    /// Bit 5: motor short circuit (电机短路).
    pub const SHORT_CIRCUIT: Self = Self(1 << 5);
    /// Bit 6: stall (电机堵转).
    pub const STALL: Self = Self(1 << 6);
    /// Bit 7: input signal lost, timeout (输入信号丢失超时).
    pub const INPUT_TIMEOUT: Self = Self(1 << 7);

    const NAMES: [&'static str; 8] = [
        "low voltage",
        "high voltage",
        "driver over-temperature",
        "motor over-temperature",
        "over-current",
        "short circuit",
        "stall",
        "input-signal timeout",
    ];

    /// True when no flag is set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// True when every flag of `other` is set.
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Both sets of flags.
    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// The names of the set flags, bit 0 first.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Self::NAMES
            .into_iter()
            .enumerate()
            .filter(move |(bit, _)| self.0 & (1 << bit) != 0)
            .map(|(_, name)| name)
    }
}

impl fmt::Display for ErrorFlags {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            return f.write_str("none");
        }
        for (i, name) in self.names().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(name)?;
        }
        Ok(())
    }
}

/// The motorState byte of the 0x9A reply (V2.36 §1, 备注 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MotorState {
    /// 0x00: on.
    On,
    /// 0x10: off.
    Off,
    /// Any other value, as received.
    Other(u8),
}

impl MotorState {
    /// The state byte `raw`.
    pub const fn from_raw(raw: u8) -> Self {
        match raw {
            0x00 => Self::On,
            0x10 => Self::Off,
            other => Self::Other(other),
        }
    }

    /// The state byte.
    pub const fn raw(self) -> u8 {
        match self {
            Self::On => 0x00,
            Self::Off => 0x10,
            Self::Other(raw) => raw,
        }
    }
}

/// The 0x9A reply (and 0x9B's): `DATA[1]` temperature int8 (1 °C/LSB),
/// `DATA[2..4]` bus voltage int16 (0.01 V/LSB), `DATA[4..6]` bus current
/// int16 (0.01 A/LSB), `DATA[6]` motorState, `DATA[7]` errorState (V2.36 §1).
/// The older layout (voltage in `DATA[3..5]` at 0.1 V) is not read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct State1 {
    /// Motor temperature, °C.
    pub temperature_c: i8,
    /// Bus voltage, 0.01 V/LSB.
    pub voltage_10mv: i16,
    /// Bus current, 0.01 A/LSB.
    pub current_10ma: i16,
    /// On or off.
    pub motor_state: MotorState,
    /// The error flags.
    pub errors: ErrorFlags,
}

impl State1 {
    /// The bus voltage, V.
    pub fn voltage_v(&self) -> f64 {
        f64::from(self.voltage_10mv) * 0.01
    }

    /// The bus current, A.
    pub fn current_a(&self) -> f64 {
        f64::from(self.current_10ma) * 0.01
    }

    pub(super) fn to_bytes(self, code: u8) -> [u8; 8] {
        let [v0, v1] = self.voltage_10mv.to_le_bytes();
        let [c0, c1] = self.current_10ma.to_le_bytes();
        let [t] = self.temperature_c.to_le_bytes();
        [
            code,
            t,
            v0,
            v1,
            c0,
            c1,
            self.motor_state.raw(),
            self.errors.0,
        ]
    }

    pub(super) fn from_bytes(d: [u8; 8]) -> Self {
        let [_, t, v0, v1, c0, c1, state, errors] = d;
        Self {
            temperature_c: i8::from_le_bytes([t]),
            voltage_10mv: i16::from_le_bytes([v0, v1]),
            current_10ma: i16::from_le_bytes([c0, c1]),
            motor_state: MotorState::from_raw(state),
            errors: ErrorFlags(errors),
        }
    }
}

/// The 0x9C reply (and that of 0xA1): `DATA[1]` temperature int8,
/// `DATA[2..4]` iq int16 (MG: 66/4096 A/LSB), `DATA[4..6]` speed int16
/// (1 dps/LSB), `DATA[6..8]` encoder uint16 (V2.36 §3). All rotor side.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct State2 {
    /// Motor temperature, °C.
    pub temperature_c: i8,
    /// Torque current, raw (see [`MotorModel::iq_a`](super::MotorModel::iq_a)).
    pub iq_raw: i16,
    /// Rotor speed, degrees per second.
    pub speed_dps: i16,
    /// Rotor encoder position, 0 .. 2^bits − 1 (16 bits on the MG4005E-i10).
    pub encoder: u16,
}

impl State2 {
    pub(super) fn to_bytes(self, code: u8) -> [u8; 8] {
        let [t] = self.temperature_c.to_le_bytes();
        let [i0, i1] = self.iq_raw.to_le_bytes();
        let [s0, s1] = self.speed_dps.to_le_bytes();
        let [e0, e1] = self.encoder.to_le_bytes();
        [code, t, i0, i1, s0, s1, e0, e1]
    }

    pub(super) fn from_bytes(d: [u8; 8]) -> Self {
        let [_, t, i0, i1, s0, s1, e0, e1] = d;
        Self {
            temperature_c: i8::from_le_bytes([t]),
            iq_raw: i16::from_le_bytes([i0, i1]),
            speed_dps: i16::from_le_bytes([s0, s1]),
            encoder: u16::from_le_bytes([e0, e1]),
        }
    }
}

/// The multi-turn rotor angle of the 0x92 reply: an int64 of 0.01°/LSB,
/// positive clockwise, sent as its low seven bytes in `DATA[1..8]` (V2.36
/// §22). Reading sign-extends from bit 55, so it spans ±2^55 LSB.
///
/// ```
/// use bowden_rig::lk::MultiTurnAngle;
/// let a = MultiTurnAngle::new(-36_000).unwrap(); // one turn counter-clockwise
/// assert_eq!(MultiTurnAngle::from_bytes7(a.to_bytes7()), a);
/// assert_eq!(a.to_bytes7(), [0x60, 0x73, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF]);
/// assert!(MultiTurnAngle::new(1 << 55).is_none());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct MultiTurnAngle(i64);

impl MultiTurnAngle {
    /// The largest value seven bytes hold.
    pub const MAX: i64 = (1 << 55) - 1;
    /// The smallest value seven bytes hold.
    pub const MIN: i64 = -(1 << 55);

    /// `centideg`, if it fits in seven bytes.
    pub const fn new(centideg: i64) -> Option<Self> {
        if centideg >= Self::MIN && centideg <= Self::MAX {
            Some(Self(centideg))
        } else {
            None
        }
    }

    /// `centideg` clamped to what seven bytes hold.
    pub fn saturating(centideg: i64) -> Self {
        Self(centideg.clamp(Self::MIN, Self::MAX))
    }

    /// The angle in 0.01° of the rotor.
    pub const fn centideg(self) -> i64 {
        self.0
    }

    /// The low seven bytes, little-endian.
    pub fn to_bytes7(self) -> [u8; 7] {
        let [b0, b1, b2, b3, b4, b5, b6, _] = self.0.to_le_bytes();
        [b0, b1, b2, b3, b4, b5, b6]
    }

    /// Reads seven little-endian bytes, sign-extending bit 55.
    pub fn from_bytes7(b: [u8; 7]) -> Self {
        let [b0, b1, b2, b3, b4, b5, b6] = b;
        let raw = i64::from_le_bytes([b0, b1, b2, b3, b4, b5, b6, 0]);
        Self((raw << 8) >> 8)
    }
}
