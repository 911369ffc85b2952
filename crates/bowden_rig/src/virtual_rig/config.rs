//! How a virtual rig is set up.

use crate::adapter::AdapterKind;
use crate::bitrate::Bitrate;
use crate::frame::StandardId;
use crate::gsusb::BtConst;
use crate::lk::{MotorId, MotorModel, ReplyIdBase};

/// How the emulated SLCAN adapter acknowledges a transmitted frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SlcanFlavor {
    /// Lawicel/CANHacker: `z\r` for `t`/`r`, `Z\r` for `T`/`R`.
    #[default]
    Lawicel,
    /// The original CANable firmware: a plain `\r` for every line.
    Canable,
}

/// An emulated secondary-encoder node (see
/// [`secondary_encoder`](crate::secondary_encoder)); it sends one frame after
/// each motor reply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SecondaryNode {
    /// Its identifier.
    pub id: StandardId,
    /// Counts per turn of the secondary pulley.
    pub counts_per_rev: u32,
}

/// The set-up of a [`VirtualRig`](super::VirtualRig). The defaults are the
/// paper's rig behind an SLCAN adapter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VirtualRigConfig {
    /// The emulated adapter's protocol.
    pub adapter: AdapterKind,
    /// How the emulated SLCAN adapter acknowledges frames.
    pub slcan_flavor: SlcanFlavor,
    /// The motor's bitrate; frames sent at another rate are lost.
    pub bus_bitrate: Bitrate,
    /// What the emulated gs_usb device answers to BT_CONST: its CAN clock
    /// and bit-timing limits (candleLight's 48 MHz bxCAN by default).
    pub gsusb_bt_const: BtConst,
    /// The emulated motor's ID.
    pub motor_id: MotorId,
    /// Where it replies: V2.36's `0x180 + ID` or V2.35's `0x140 + ID`.
    pub reply_id_base: ReplyIdBase,
    /// Its constants.
    pub motor: MotorModel,
    /// The encoder reading at angle 0 (so a test can start near the wrap).
    pub encoder_offset_counts: u16,
    /// Whether the motor is on at power-up. V2.36 §5 calls on the default
    /// state after power-up.
    pub starts_on: bool,
    /// An optional secondary-encoder node.
    pub secondary: Option<SecondaryNode>,
    /// Ambient (and initial motor) temperature, °C.
    pub ambient_c: f64,
    /// Bus voltage, V. The MG4005 runs at 24 V nominal.
    pub bus_voltage_v: f64,
    /// The motor's input-signal timeout, ms (errorState bit 7): on, and no
    /// command for this long, it drops the torque to zero and latches the
    /// flag. `None`: off, as a motor fresh from the factory may be. On at
    /// 50 ms by default, as docs/HARDWARE.md asks of a real one.
    pub input_timeout_ms: Option<f64>,
}

impl Default for VirtualRigConfig {
    fn default() -> Self {
        Self {
            adapter: AdapterKind::Slcan,
            slcan_flavor: SlcanFlavor::Lawicel,
            bus_bitrate: Bitrate::Mbps1,
            gsusb_bt_const: BtConst::CANDLELIGHT,
            motor_id: MotorId::default(),
            reply_id_base: ReplyIdBase::V236,
            motor: MotorModel::MG4005E_I10,
            encoder_offset_counts: 0,
            starts_on: true,
            secondary: None,
            ambient_c: 30.0,
            bus_voltage_v: 24.0,
            input_timeout_ms: Some(50.0),
        }
    }
}
