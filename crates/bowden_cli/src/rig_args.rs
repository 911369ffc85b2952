//! The options `bowden rig` and `bowden drive` share: the adapter's protocol
//! and the motor's ID.

use bowden_rig::{AdapterKind, MotorId};
use clap::ValueEnum;

/// Which protocol the serial USB-CAN adapter speaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AdapterArg {
    /// SLCAN / Lawicel ASCII: CANable (slcan firmware) and friends.
    Slcan,
    /// The USB-CAN-A binary protocol: the CH340 "USB-CAN Analyzer".
    Usbcana,
}

impl AdapterArg {
    /// The protocol, as `bowden_rig` names it.
    pub fn kind(self) -> AdapterKind {
        match self {
            Self::Slcan => AdapterKind::Slcan,
            Self::Usbcana => AdapterKind::UsbCanA,
        }
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Slcan => "slcan",
            Self::Usbcana => "usbcana",
        }
    }
}

/// The motor's ID (1–32: commands go to 0x140 + ID). clap has checked the
/// range already; the check here keeps the conversion free of `unwrap`.
pub fn motor_id(raw: u8) -> Result<MotorId, String> {
    MotorId::new(raw).ok_or_else(|| {
        format!(
            "--motor-id {raw}: the LK protocol numbers motors 1 to {}",
            MotorId::MAX
        )
    })
}

/// The clap parser for `--motor-id`.
pub fn motor_id_parser() -> clap::builder::RangedI64ValueParser<u8> {
    clap::value_parser!(u8).range(1..=i64::from(MotorId::MAX))
}
