//! The control requests of gs_usb and the structs they carry, byte for
//! byte as `drivers/net/can/usb/gs_usb.c` defines them (all `__le32`).

use alloc::vec::Vec;

use super::error::GsUsbError;
use super::BYTE_ORDER;

/// `enum gs_usb_breq`: the vendor requests this host sends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Request {
    /// `GS_USB_BREQ_HOST_FORMAT` (0): `gs_host_config`, the byte order.
    HostFormat = 0,
    /// `GS_USB_BREQ_BITTIMING` (1): `gs_device_bittiming`.
    Bittiming = 1,
    /// `GS_USB_BREQ_MODE` (2): `gs_device_mode`, start or reset.
    Mode = 2,
    /// `GS_USB_BREQ_BT_CONST` (4): `gs_device_bt_const`, read.
    BtConst = 4,
    /// `GS_USB_BREQ_DEVICE_CONFIG` (5): `gs_device_config`, read.
    DeviceConfig = 5,
}

impl Request {
    /// The request's name in the kernel, without `GS_USB_BREQ_`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::HostFormat => "HOST_FORMAT",
            Self::Bittiming => "BITTIMING",
            Self::Mode => "MODE",
            Self::BtConst => "BT_CONST",
            Self::DeviceConfig => "DEVICE_CONFIG",
        }
    }

    /// The request of code `code`, if this host knows it.
    pub fn from_code(code: u8) -> Option<Self> {
        [
            Self::HostFormat,
            Self::Bittiming,
            Self::Mode,
            Self::BtConst,
            Self::DeviceConfig,
        ]
        .into_iter()
        .find(|r| *r as u8 == code)
    }
}

/// The direction of a control transfer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Host to device (`USB_DIR_OUT`), with data.
    Out,
    /// Device to host (`USB_DIR_IN`), reading `length` bytes.
    In,
}

/// One vendor control transfer to the interface: what the caller hands to
/// WebUSB's `controlTransferOut`/`In` (`requestType: "vendor"`, `recipient:
/// "interface"`) or to a USB library.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ControlTransfer {
    /// Out with `data`, or in for `length` bytes.
    pub direction: Direction,
    /// `bRequest`.
    pub request: Request,
    /// `wValue`.
    pub value: u16,
    /// `wIndex`.
    pub index: u16,
    /// What an OUT transfer sends (empty for IN).
    pub data: Vec<u8>,
    /// How many bytes an IN transfer reads (0 for OUT).
    pub length: u16,
}

impl ControlTransfer {
    /// `bmRequestType`: vendor, interface, and the direction bit.
    pub const fn request_type(&self) -> u8 {
        // USB_TYPE_VENDOR (0x40) | USB_RECIP_INTERFACE (0x01), USB_DIR_IN 0x80.
        match self.direction {
            Direction::Out => 0x41,
            Direction::In => 0xC1,
        }
    }

    pub(super) fn out(request: Request, value: u16, index: u16, data: &[u8]) -> Self {
        Self {
            direction: Direction::Out,
            request,
            value,
            index,
            data: data.to_vec(),
            length: 0,
        }
    }

    pub(super) fn read(request: Request, value: u16, index: u16, length: usize) -> Self {
        Self {
            direction: Direction::In,
            request,
            value,
            index,
            data: Vec::new(),
            length: u16::try_from(length).unwrap_or(u16::MAX),
        }
    }
}

fn le32(bytes: &[u8], i: usize) -> u32 {
    let mut b = [0u8; 4];
    if let Some(s) = bytes.get(i * 4..i * 4 + 4) {
        b.copy_from_slice(s);
    }
    u32::from_le_bytes(b)
}

fn put_le32(out: &mut [u8], words: &[u32]) {
    for (chunk, w) in out.chunks_exact_mut(4).zip(words) {
        chunk.copy_from_slice(&w.to_le_bytes());
    }
}

/// `struct gs_host_config { __le32 byte_order; }`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HostConfig {
    /// Always [`BYTE_ORDER`], 0x0000beef.
    pub byte_order: u32,
}

impl Default for HostConfig {
    fn default() -> Self {
        Self {
            byte_order: BYTE_ORDER,
        }
    }
}

impl HostConfig {
    /// Its 4 bytes.
    pub fn encode(&self) -> [u8; 4] {
        self.byte_order.to_le_bytes()
    }

    /// Reads it back (the emulated device does).
    pub fn decode(bytes: &[u8]) -> Result<Self, GsUsbError> {
        short(Request::HostFormat, bytes, 4)?;
        Ok(Self {
            byte_order: le32(bytes, 0),
        })
    }
}

/// `struct gs_device_config`: 3 reserved bytes, `icount` (channels − 1),
/// `sw_version`, `hw_version`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct DeviceConfig {
    /// The number of CAN channels, less one.
    pub icount: u8,
    /// The firmware's version.
    pub sw_version: u32,
    /// The hardware's version.
    pub hw_version: u32,
}

impl DeviceConfig {
    /// `sizeof(struct gs_device_config)`.
    pub const LEN: usize = 12;

    /// Its 12 bytes.
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut out = [0u8; Self::LEN];
        out[3] = self.icount;
        put_le32(&mut out[4..], &[self.sw_version, self.hw_version]);
        out
    }

    /// Reads the device's answer; fewer than 12 bytes is an error.
    pub fn decode(bytes: &[u8]) -> Result<Self, GsUsbError> {
        short(Request::DeviceConfig, bytes, Self::LEN)?;
        Ok(Self {
            icount: bytes.get(3).copied().unwrap_or(0),
            sw_version: le32(bytes, 1),
            hw_version: le32(bytes, 2),
        })
    }
}

/// `struct gs_device_bt_const`: the device's features, its CAN clock and
/// the limits of its bit-timing registers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BtConst {
    /// `GS_CAN_FEATURE_*` bits.
    pub feature: u32,
    /// The CAN controller's clock, Hz.
    pub fclk_can: u32,
    /// Time segment 1 (prop_seg + phase_seg1), in time quanta.
    pub tseg1_min: u32,
    /// See `tseg1_min`.
    pub tseg1_max: u32,
    /// Time segment 2 (phase_seg2).
    pub tseg2_min: u32,
    /// See `tseg2_min`.
    pub tseg2_max: u32,
    /// The largest synchronisation jump width.
    pub sjw_max: u32,
    /// The bit-rate prescaler's range and step.
    pub brp_min: u32,
    /// See `brp_min`.
    pub brp_max: u32,
    /// See `brp_min`.
    pub brp_inc: u32,
}

impl BtConst {
    /// `sizeof(struct gs_device_bt_const)`.
    pub const LEN: usize = 40;

    /// candleLight_fw's bxCAN constants (`src/can/bxcan.c`) on its 48 MHz
    /// STM32F0, without the feature bits.
    pub const CANDLELIGHT: Self = Self {
        feature: 0,
        fclk_can: 48_000_000,
        tseg1_min: 1,
        tseg1_max: 16,
        tseg2_min: 1,
        tseg2_max: 8,
        sjw_max: 4,
        brp_min: 1,
        brp_max: 1024,
        brp_inc: 1,
    };

    /// Its 40 bytes.
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut out = [0u8; Self::LEN];
        put_le32(
            &mut out,
            &[
                self.feature,
                self.fclk_can,
                self.tseg1_min,
                self.tseg1_max,
                self.tseg2_min,
                self.tseg2_max,
                self.sjw_max,
                self.brp_min,
                self.brp_max,
                self.brp_inc,
            ],
        );
        out
    }

    /// Reads the device's answer; fewer than 40 bytes is an error.
    pub fn decode(bytes: &[u8]) -> Result<Self, GsUsbError> {
        short(Request::BtConst, bytes, Self::LEN)?;
        let w = |i| le32(bytes, i);
        Ok(Self {
            feature: w(0),
            fclk_can: w(1),
            tseg1_min: w(2),
            tseg1_max: w(3),
            tseg2_min: w(4),
            tseg2_max: w(5),
            sjw_max: w(6),
            brp_min: w(7),
            brp_max: w(8),
            brp_inc: w(9),
        })
    }
}

/// `struct gs_device_bittiming`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DeviceBittiming {
    /// Propagation segment, time quanta.
    pub prop_seg: u32,
    /// Phase segment 1.
    pub phase_seg1: u32,
    /// Phase segment 2.
    pub phase_seg2: u32,
    /// Synchronisation jump width.
    pub sjw: u32,
    /// Bit-rate prescaler.
    pub brp: u32,
}

impl DeviceBittiming {
    /// `sizeof(struct gs_device_bittiming)`.
    pub const LEN: usize = 20;

    /// Its 20 bytes.
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut out = [0u8; Self::LEN];
        put_le32(
            &mut out,
            &[
                self.prop_seg,
                self.phase_seg1,
                self.phase_seg2,
                self.sjw,
                self.brp,
            ],
        );
        out
    }

    /// Reads it back (the emulated device does).
    pub fn decode(bytes: &[u8]) -> Result<Self, GsUsbError> {
        short(Request::Bittiming, bytes, Self::LEN)?;
        let w = |i| le32(bytes, i);
        Ok(Self {
            prop_seg: w(0),
            phase_seg1: w(1),
            phase_seg2: w(2),
            sjw: w(3),
            brp: w(4),
        })
    }
}

/// `struct gs_device_mode { __le32 mode; __le32 flags; }`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DeviceMode {
    /// `GS_CAN_MODE_RESET` (0) or `GS_CAN_MODE_START` (1).
    pub mode: u32,
    /// `GS_CAN_MODE_*` flags (listen-only, loopback, timestamps…).
    pub flags: u32,
}

impl DeviceMode {
    /// `sizeof(struct gs_device_mode)`.
    pub const LEN: usize = 8;

    /// Its 8 bytes.
    pub fn encode(&self) -> [u8; Self::LEN] {
        let mut out = [0u8; Self::LEN];
        put_le32(&mut out, &[self.mode, self.flags]);
        out
    }

    /// Reads it back (the emulated device does).
    pub fn decode(bytes: &[u8]) -> Result<Self, GsUsbError> {
        short(Request::Mode, bytes, Self::LEN)?;
        Ok(Self {
            mode: le32(bytes, 0),
            flags: le32(bytes, 1),
        })
    }
}

fn short(request: Request, bytes: &[u8], expected: usize) -> Result<(), GsUsbError> {
    if bytes.len() < expected {
        Err(GsUsbError::ShortReply {
            request,
            expected,
            got: bytes.len(),
        })
    } else {
        Ok(())
    }
}
