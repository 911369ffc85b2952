//! The host's set-up of a gs_usb device, in the kernel's order: find the
//! vendor interface and its bulk endpoints, then HOST_FORMAT, DEVICE_CONFIG
//! (`gs_usb_probe`), BT_CONST (`gs_make_candev`), BITTIMING
//! (`gs_usb_set_bittiming`) and MODE start (`gs_can_open`). The caller runs
//! each control transfer and hands back what came; nothing here does I/O.

use alloc::string::ToString;
use alloc::vec::Vec;

use super::bittiming::{BitTiming, SAMPLE_POINT_PERMILLE};
use super::control::{
    BtConst, ControlTransfer, DeviceConfig, DeviceMode, Direction, HostConfig, Request,
};
use super::error::GsUsbError;
use super::{MODE_RESET, MODE_START};
use crate::bitrate::Bitrate;

/// The USB class of a vendor-specific interface.
pub const VENDOR_CLASS: u8 = 0xFF;

/// The kernel's `GS_MAX_INTF`: the most CAN channels of one device.
pub const MAX_CHANNELS: u32 = 3;

/// An endpoint's transfer type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EndpointKind {
    /// Bulk, as gs_usb's two are.
    Bulk,
    /// Interrupt.
    Interrupt,
    /// Isochronous.
    Isochronous,
}

/// One endpoint of an interface, as WebUSB's `USBEndpoint` or a USB
/// library describes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Endpoint {
    /// Its number, 1–15 (without the direction bit).
    pub number: u8,
    /// In (device to host) or out.
    pub direction: Direction,
    /// Its transfer type.
    pub kind: EndpointKind,
}

/// One interface of the device's active configuration (alternate 0).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UsbInterface {
    /// `bInterfaceNumber`.
    pub number: u8,
    /// `bInterfaceClass`.
    pub class: u8,
    /// Its endpoints.
    pub endpoints: Vec<Endpoint>,
}

/// The interface gs_usb talks through, and its two bulk endpoints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct GsUsbInterface {
    /// `bInterfaceNumber`: what to claim, and HOST_FORMAT's index.
    pub number: u8,
    /// The bulk IN endpoint's number (1 on candleLight).
    pub endpoint_in: u8,
    /// The bulk OUT endpoint's number (2 on candleLight).
    pub endpoint_out: u8,
}

impl GsUsbInterface {
    /// The first vendor-class interface and its first bulk IN and OUT
    /// endpoints (as the driver's `usb_find_common_endpoints`). A device
    /// with none is not a gs_usb device; one without both endpoints is
    /// refused too.
    ///
    /// ```
    /// use bowden_rig::gsusb::{Direction, Endpoint, EndpointKind, GsUsbInterface, UsbInterface};
    /// let bulk = |number, direction| Endpoint { number, direction, kind: EndpointKind::Bulk };
    /// let candle = UsbInterface { number: 0, class: 0xFF, endpoints: vec![bulk(1, Direction::In), bulk(2, Direction::Out)] };
    /// assert_eq!(GsUsbInterface::find(&[candle]).unwrap().endpoint_out, 2);
    /// let cdc = UsbInterface { number: 0, class: 0x02, endpoints: vec![] };
    /// assert!(GsUsbInterface::find(&[cdc]).unwrap_err().to_string().contains("not a gs_usb"));
    /// ```
    pub fn find(interfaces: &[UsbInterface]) -> Result<Self, GsUsbError> {
        let Some(vendor) = interfaces.iter().find(|i| i.class == VENDOR_CLASS) else {
            return Err(GsUsbError::NotGsUsb {
                classes: interfaces.iter().map(|i| i.class).collect(),
            });
        };
        let bulk = |direction| {
            vendor
                .endpoints
                .iter()
                .find(|e| e.kind == EndpointKind::Bulk && e.direction == direction)
                .map(|e| e.number)
        };
        match (bulk(Direction::In), bulk(Direction::Out)) {
            (Some(endpoint_in), Some(endpoint_out)) => Ok(Self {
                number: vendor.number,
                endpoint_in,
                endpoint_out,
            }),
            _ => Err(GsUsbError::TooFewEndpoints {
                interface: vendor.number,
                bulk: vendor
                    .endpoints
                    .iter()
                    .filter(|e| e.kind == EndpointKind::Bulk)
                    .count(),
            }),
        }
    }
}

/// How a control transfer ended, as the caller saw it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlOutcome<'a> {
    /// Done: for IN, the bytes read (for OUT, nothing).
    Done(&'a [u8]),
    /// Not done: `stall`, `babble`, `timeout` or the library's words.
    Failed(&'a str),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    HostFormat,
    DeviceConfig,
    BtConst,
    Bittiming,
    Start,
    Done,
}

/// The set-up of one gs_usb channel at a bitrate: a plan of control
/// transfers, each made from the answers before it.
///
/// ```
/// use bowden_rig::gsusb::{BtConst, ControlOutcome, DeviceConfig, GsUsbInterface, GsUsbSetup, Request};
/// use bowden_rig::Bitrate;
/// let iface = GsUsbInterface { number: 0, endpoint_in: 1, endpoint_out: 2 };
/// let mut setup = GsUsbSetup::new(iface, Bitrate::Mbps1);
/// let mut t = setup.first();
/// let device = DeviceConfig::default().encode();
/// let limits = BtConst::CANDLELIGHT.encode();
/// let mut asked = vec![];
/// loop {
///     asked.push(t.request);
///     let reply: &[u8] = match t.request {
///         Request::DeviceConfig => &device,
///         Request::BtConst => &limits,
///         _ => &[],
///     };
///     match setup.next(ControlOutcome::Done(reply)).unwrap() {
///         Some(next) => t = next,
///         None => break,
///     }
/// }
/// use Request::*;
/// assert_eq!(asked, [HostFormat, DeviceConfig, BtConst, Bittiming, Mode]);
/// assert_eq!(setup.bit_timing().unwrap().bitrate_bps, 1_000_000);
/// ```
#[derive(Clone, Debug)]
pub struct GsUsbSetup {
    interface: GsUsbInterface,
    bitrate: Bitrate,
    step: Step,
    device: Option<DeviceConfig>,
    bt_const: Option<BtConst>,
    timing: Option<BitTiming>,
    started: bool,
}

impl GsUsbSetup {
    /// The channel this host drives: the first (one-channel adapters).
    pub const CHANNEL: u16 = 0;

    /// A set-up of channel 0 of `interface` at `bitrate`.
    pub fn new(interface: GsUsbInterface, bitrate: Bitrate) -> Self {
        Self {
            interface,
            bitrate,
            step: Step::HostFormat,
            device: None,
            bt_const: None,
            timing: None,
            started: false,
        }
    }

    /// The interface it sets up.
    pub fn interface(&self) -> GsUsbInterface {
        self.interface
    }

    /// The first transfer: HOST_FORMAT, `gs_host_config` 0x0000beef.
    pub fn first(&self) -> ControlTransfer {
        ControlTransfer::out(
            Request::HostFormat,
            1,
            u16::from(self.interface.number),
            &HostConfig::default().encode(),
        )
    }

    /// Takes how the last transfer ended and gives the next, or `None` when
    /// the channel is started. A failed transfer, a short or impossible
    /// answer, or a bitrate the device's clock cannot make is an error that
    /// says so; the caller then resets nothing and lets the device go.
    pub fn next(
        &mut self,
        outcome: ControlOutcome<'_>,
    ) -> Result<Option<ControlTransfer>, GsUsbError> {
        let request = match self.step {
            Step::HostFormat => Request::HostFormat,
            Step::DeviceConfig => Request::DeviceConfig,
            Step::BtConst => Request::BtConst,
            Step::Bittiming => Request::Bittiming,
            Step::Start => Request::Mode,
            Step::Done => return Err(GsUsbError::Finished),
        };
        let reply = match outcome {
            ControlOutcome::Done(reply) => reply,
            ControlOutcome::Failed(status) => {
                self.step = Step::Done;
                return Err(GsUsbError::Refused {
                    request,
                    status: status.to_string(),
                });
            }
        };
        let result = self.advance(reply);
        if result.is_err() {
            self.step = Step::Done;
        }
        result
    }

    fn advance(&mut self, reply: &[u8]) -> Result<Option<ControlTransfer>, GsUsbError> {
        let channel = Self::CHANNEL;
        let iface = u16::from(self.interface.number);
        match self.step {
            Step::HostFormat => {
                self.step = Step::DeviceConfig;
                Ok(Some(ControlTransfer::read(
                    Request::DeviceConfig,
                    1,
                    iface,
                    DeviceConfig::LEN,
                )))
            }
            Step::DeviceConfig => {
                let device = DeviceConfig::decode(reply)?;
                let channels = u32::from(device.icount) + 1;
                if channels > MAX_CHANNELS {
                    return Err(GsUsbError::TooManyChannels { channels });
                }
                self.device = Some(device);
                self.step = Step::BtConst;
                Ok(Some(ControlTransfer::read(
                    Request::BtConst,
                    channel,
                    0,
                    BtConst::LEN,
                )))
            }
            Step::BtConst => {
                let limits = BtConst::decode(reply)?;
                let timing = BitTiming::calculate(self.bitrate, &limits, SAMPLE_POINT_PERMILLE)?;
                self.bt_const = Some(limits);
                self.timing = Some(timing);
                self.step = Step::Bittiming;
                Ok(Some(ControlTransfer::out(
                    Request::Bittiming,
                    channel,
                    0,
                    &timing.timing.encode(),
                )))
            }
            Step::Bittiming => {
                self.step = Step::Start;
                // No flags: normal mode, and host frames without timestamps.
                let mode = DeviceMode {
                    mode: MODE_START,
                    flags: 0,
                };
                Ok(Some(ControlTransfer::out(
                    Request::Mode,
                    channel,
                    0,
                    &mode.encode(),
                )))
            }
            Step::Start => {
                self.step = Step::Done;
                self.started = true;
                Ok(None)
            }
            Step::Done => Err(GsUsbError::Finished),
        }
    }

    /// True once MODE start has been answered.
    pub fn is_started(&self) -> bool {
        self.started
    }

    /// The device's configuration, once read.
    pub fn device_config(&self) -> Option<DeviceConfig> {
        self.device
    }

    /// The device's bit-timing limits, once read.
    pub fn bt_const(&self) -> Option<BtConst> {
        self.bt_const
    }

    /// The bit timing sent, once computed.
    pub fn bit_timing(&self) -> Option<BitTiming> {
        self.timing
    }

    /// MODE reset of the channel (`gs_cmd_reset`): what closes it.
    pub fn reset(&self) -> ControlTransfer {
        let mode = DeviceMode {
            mode: MODE_RESET,
            flags: 0,
        };
        ControlTransfer::out(Request::Mode, Self::CHANNEL, 0, &mode.encode())
    }
}
